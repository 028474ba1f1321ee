// The key tables of the documents are those the code describes: a key added,
// renamed or given another default without regenerating them fails here.
#include "demix/scenario/scenario_doc.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <stdexcept>

namespace demix {
namespace {

std::string read_doc(const std::string& name) {
  std::ifstream in(std::string(DEMIX_SOURCE_DIR) + "/" + name, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

TEST(ScenarioDoc, CommittedKeyTablesAreCurrent) {
  std::vector<std::string> found;
  for (const char* doc : {"docs/scenario.md", "docs/contact-laws.md"}) {
    const std::string text = read_doc(doc);
    ASSERT_FALSE(text.empty()) << doc;
    EXPECT_EQ(with_key_tables(text, &found), text)
        << doc << "'s key tables are stale: run build/demix validate --update-key-tables "
        << "docs/scenario.md docs/contact-laws.md";
  }
  // Every section and every law has its table somewhere.
  for (const std::string& name : key_table_names())
    EXPECT_NE(std::find(found.begin(), found.end(), name), found.end()) << "no table " << name;
}

TEST(ScenarioDoc, TablesAreRegeneratedBetweenTheirMarkers) {
  const std::string doc =
      "# x\n<!-- key table neighbor (generated) -->\nstale\n<!-- end of key table -->\nafter\n";
  std::vector<std::string> names;
  const std::string out = with_key_tables(doc, &names);
  EXPECT_EQ(names, std::vector<std::string>{"neighbor"});
  EXPECT_EQ(out.find("stale"), std::string::npos);
  EXPECT_NE(out.find("| `skin` | `0.001` | m | demix |"), std::string::npos) << out;
  EXPECT_NE(out.find("<!-- end of key table -->\nafter\n"), std::string::npos);
  EXPECT_EQ(with_key_tables(out), out);
  EXPECT_THROW(with_key_tables("<!-- key table nosuch -->\n<!-- end of key table -->\n"),
               std::invalid_argument);
  EXPECT_THROW(with_key_tables("<!-- key table neighbor -->\n| no end\n"), std::invalid_argument);
}

TEST(ScenarioDoc, EveryLawHasATableOfItsKeys) {
  const std::string hooke = key_table("law.hooke");
  EXPECT_NE(hooke.find("| `contact.k_n` | required | N/m |"), std::string::npos) << hooke;
  EXPECT_NE(hooke.find("| `contact.k_t` | 2/7 k_n | N/m | LAMMPS |"), std::string::npos) << hooke;
  const std::string paper = key_table("law.paper");
  EXPECT_NE(paper.find("| `material.youngs_modulus` | `1.0e7` | Pa | MODEL.md |"),
            std::string::npos)
      << paper;
}

}  // namespace
}  // namespace demix
