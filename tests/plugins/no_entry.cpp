// A shared library that is not a Percept plugin: it has no manifest entry.
extern "C" int percept_not_a_plugin() { return 42; }
