// A shared library that is not a formation law plug-in (no FORMATION_REGISTER_LAW).
extern "C" int formation_something_else() { return 1; }
