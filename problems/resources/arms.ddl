DOMAIN ARMS {

	TEMPORAL_MODULE temporal_module = [0, 100], 100;

	// A power bus of 10 units that the two arms' work (6 each) cannot share, and a battery
	// [0, 10] that starts at 5, drained by 4 by each work, refilled by 5 by a charge, which
	// takes 5 to 8 time units (nature decides) and needs the sun.
	COMP_TYPE RenewableResource PowerType (10)
	COMP_TYPE ConsumableResource BatteryType (0, 10, 5)

	COMP_TYPE SingletonStateVariable ArmType (Idle(), Work())
	{
		VALUE Idle() [1, +INF]
		MEETS {
			Work();
		}

		VALUE Work() [10, 10]
		MEETS {
			Idle();
		}
	}

	COMP_TYPE SingletonStateVariable ChargerType (Off(), _Charge())
	{
		VALUE Off() [1, +INF]
		MEETS {
			_Charge();
		}

		VALUE _Charge() [5, 8]
		MEETS {
			Off();
		}
	}

	COMP_TYPE SingletonStateVariable SunType (Hidden(), Visible())
	{
		VALUE Hidden() [1, +INF]
		MEETS {
			Visible();
		}

		VALUE Visible() [1, +INF]
		MEETS {
			Hidden();
		}
	}

	COMPONENT Power {FLEXIBLE bus(primitive)} : PowerType;
	COMPONENT Battery {FLEXIBLE level(primitive)} : BatteryType;
	COMPONENT Left {FLEXIBLE arm(primitive)} : ArmType;
	COMPONENT Right {FLEXIBLE arm(primitive)} : ArmType;
	COMPONENT Charger {FLEXIBLE state(primitive)} : ChargerType;
	COMPONENT Sun {FLEXIBLE light(uncontrollable)} : SunType;

	SYNCHRONIZE Left.arm
	{
		VALUE Work()
		{
			p <!> Power.bus.REQUIREMENT(?power);
			c <!> Battery.level.CONSUMPTION(?energy);

			EQUALS p;
			EQUALS c;

			?power = 6;
			?energy = 4;
		}
	}

	SYNCHRONIZE Right.arm
	{
		VALUE Work()
		{
			p <!> Power.bus.REQUIREMENT(?power);
			c <!> Battery.level.CONSUMPTION(?energy);

			EQUALS p;
			EQUALS c;

			?power = 6;
			?energy = 4;
		}
	}

	SYNCHRONIZE Battery.level
	{
		VALUE PRODUCTION(?energy)
		{
			ch <!> Charger.state._Charge();
			EQUALS ch;
			?energy = 5;
		}
	}

	SYNCHRONIZE Charger.state
	{
		VALUE _Charge()
		{
			s <?> Sun.light.Visible();
			DURING [0, +INF] [0, +INF] s;
		}
	}
}
