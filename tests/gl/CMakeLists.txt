# libOSMesa is opened on first use (lib/gl/osmesa_library.h), not linked: the test executable
# links st_cli (every library the CLI links) and checks the library is absent until the first
# context.
st_add_test(test_gl SOURCES test_osmesa_library.cpp LIBS st_gl)
