// The committed DBC is the one the protocol table generates (they cannot drift apart).
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

#include "rwtacho/can/dbc_writer.hpp"

TEST(Dbc, CommittedFileEqualsTheGeneratedOne) {
  std::ifstream in(RWTACHO_DBC_PATH);
  ASSERT_TRUE(in) << "cannot read " << RWTACHO_DBC_PATH;
  std::ostringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), rwtacho::can::generateDbc())
      << "docs/rwtacho.dbc is stale: regenerate it with build/host-release/src/can/rwtacho_dbcgen > docs/rwtacho.dbc";
}
