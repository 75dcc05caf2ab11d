// W0206: a variable repeated within one successor over two types (the authors' sir domain): ignored, the name stays the first parameter's
DOMAIN Sir {
	TEMPORAL_MODULE tm = [0, 100], 100;
	PAR_TYPE EnumerationParameterType contents = { ex1, ex2 };
	PAR_TYPE EnumerationParameterType levels = { low, high };
	COMP_TYPE SingletonStateVariable AssistantType (Idle(), Act(contents, levels)) {
		VALUE Idle() [1, +INF] MEETS { Act(?s, ?s); }
		VALUE Act(?c, ?l) [5, 8] MEETS { Idle(); }
	}
	COMPONENT Robot { FLEXIBLE tasks(primitive) } : AssistantType;
}
