#include <gtest/gtest.h>
#include "mesh/read_mesh.h"
TEST(ReadObj, Placeholder) { SUCCEED(); }
