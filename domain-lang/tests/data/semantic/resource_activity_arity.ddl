// E0210: a resource activity with two parameters (it has one, the amount)
DOMAIN Base {
	TEMPORAL_MODULE tm = [0, 100], 100;
	PAR_TYPE EnumerationParameterType location = { base, site1, site2 };
	PAR_TYPE NumericParameterType coord = [-1000, 1000];
	COMP_TYPE SingletonStateVariable RoverType (Idle(), At(location), _GoingTo(location)) {
		VALUE Idle() [1, +INF] MEETS { _GoingTo(?l); }
		VALUE At(?l) [1, +INF] MEETS { _GoingTo(?d); Idle(); ?d != ?l; }
		VALUE _GoingTo(?l) [5, 10] MEETS { At(?d); ?d = ?l; }
	}
	COMP_TYPE SingletonStateVariable ArmType (Stowed(), Moving(coord), Pointing(coord)) {
		VALUE Stowed() [1, +INF] MEETS { Moving(?a); }
		VALUE Moving(?a) [2, 4] MEETS { Pointing(?b); ?b = ?a; }
		VALUE Pointing(?a) [1, +INF] MEETS { Stowed(); Moving(?b); }
	}
	COMP_TYPE SingletonStateVariable WindowType (Visible(), NotVisible()) {
		VALUE Visible() [1, +INF] MEETS { NotVisible(); }
		VALUE NotVisible() [1, +INF] MEETS { Visible(); }
	}
	COMP_TYPE RenewableResource PowerType (10)
	COMP_TYPE ConsumableResource BatteryType (5, 35)
	COMPONENT Rover { FLEXIBLE nav(functional) } : RoverType;
	COMPONENT Arm { FLEXIBLE arm(primitive) } : ArmType;
	COMPONENT Window { FLEXIBLE channel(uncontrollable) } : WindowType;
	COMPONENT Power { FLEXIBLE p(primitive) } : PowerType;
	COMPONENT Battery { FLEXIBLE level(primitive) } : BatteryType;
	SYNCHRONIZE Rover.nav {
		VALUE _GoingTo(?l) {
			cd0 <?> Window.channel.Visible();
			cd1 Arm.arm.Stowed();
			DURING [0, +INF] [0, +INF] cd0;
			CONTAINS [0, +INF] [0, +INF] cd1;
		}
	}
	SYNCHRONIZE Arm.arm {
		VALUE Moving(?a) {
			cd0 Power.p.REQUIREMENT(?w, ?x);
			EQUALS cd0;
		}
	}
}
