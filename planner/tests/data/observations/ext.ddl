DOMAIN EXT { TEMPORAL_MODULE tm = [0, 100], 100;
  COMP_TYPE SingletonStateVariable WinType (None(), Visible()) {
    VALUE None() [1, +INF] MEETS { Visible(); }  VALUE Visible() [1, +INF] MEETS { None(); } }
  COMP_TYPE SingletonStateVariable CamType (Idle(), Shoot()) {
    VALUE Idle() [1, +INF] MEETS { Shoot(); }  VALUE Shoot() [5, 5] MEETS { Idle(); } }
  COMPONENT Win {FLEXIBLE w(uncontrollable)} : WinType;
  COMPONENT Cam {FLEXIBLE c(primitive)} : CamType; }
