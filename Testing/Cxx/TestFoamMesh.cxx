#include "FoamGenerators.h"
#include "FoamMesh.h"
#include "FoamValidate.h"

#include <gtest/gtest.h>

TEST(FoamMesh, Placeholder)
{
  foam::Mesh m;
  std::string err;
  ASSERT_TRUE(foam::MakeDoubleBubble(1.0, 1.0, 0.00025, m, &err)) << err;
  EXPECT_TRUE(foam::Validate(m).Ok());
}
