DOMAIN W { TEMPORAL_MODULE tm = [0, 200], 200;
  COMP_TYPE SingletonStateVariable WindowType (_Visible(), NotVisible()) {
    VALUE _Visible() [35, 50] MEETS { NotVisible(); }
    VALUE NotVisible() [1, +INF] MEETS { _Visible(); } }
  COMPONENT GroundStation {FLEXIBLE visibility(primitive)} : WindowType; }
