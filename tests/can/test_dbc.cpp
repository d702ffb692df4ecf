// The committed DBC is the one the protocol table generates (they cannot drift apart).
#include <fstream>
#include <gtest/gtest.h>
#include <sstream>

#include "rwtacho/can/dbc_writer.hpp"
#include "rwtacho/can/doc_writer.hpp"

TEST(Dbc, CommittedFileEqualsTheGeneratedOne) {
  std::ifstream in(RWTACHO_DBC_PATH);
  ASSERT_TRUE(in) << "cannot read " << RWTACHO_DBC_PATH;
  std::ostringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), rwtacho::can::generateDbc())
      << "docs/rwtacho.dbc is stale: regenerate it with build/host-release/src/can/rwtacho_dbcgen > docs/rwtacho.dbc";
}

TEST(Dbc, ProtocolDocTablesEqualTheGeneratedOnes) {
  std::ifstream in(RWTACHO_PROTOCOL_DOC_PATH);
  ASSERT_TRUE(in) << "cannot read " << RWTACHO_PROTOCOL_DOC_PATH;
  std::ostringstream s;
  s << in.rdbuf();
  const std::string doc = s.str();
  const std::string begin = "<!-- generated: rwtacho_dbcgen --markdown -->\n";
  const std::string end = "<!-- end generated -->";
  const auto a = doc.find(begin);
  const auto b = doc.find(end);
  ASSERT_NE(a, std::string::npos);
  ASSERT_NE(b, std::string::npos);
  EXPECT_EQ(doc.substr(a + begin.size(), b - a - begin.size()), rwtacho::can::generateSignalTables())
      << "docs/can-protocol.md's tables are stale: regenerate with rwtacho_dbcgen --markdown";
}
