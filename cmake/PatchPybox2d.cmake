# pybox2d's Box2D reports a failed b2Assert as a Python exception (b2Settings.h
# includes Python.h); treevo's walker links it without Python, with plain asserts.
file(READ "Box2D/Common/b2Settings.h" settings)
string(REPLACE "#define USE_EXCEPTIONS" "" settings "${settings}")
file(WRITE "Box2D/Common/b2Settings.h" "${settings}")
