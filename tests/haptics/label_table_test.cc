#include "haptics/label_table.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>
#include <utility>

namespace hapnav::haptics {
namespace {

LabelTable NerveAndKidney() {
  LabelTable table;
  table.Add({7, "nerve", {255, 220, 0}});
  table.Add({2, "kidney_left", {180, 60, 40}});
  return table;
}

void ExpectAddThrows(LabelTable* table, LabelInfo info, const std::string& fragment) {
  const std::size_t before = table->entries().size();
  try {
    table->Add(std::move(info));
    ADD_FAILURE() << "expected std::invalid_argument containing '" << fragment << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("LabelTable::Add"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
  EXPECT_EQ(table->entries().size(), before) << "a rejected Add must leave the table unchanged";
}

TEST(LabelTableTest, FindsByIdAndByNameInInsertionOrder) {
  const LabelTable table = NerveAndKidney();
  ASSERT_EQ(table.entries().size(), 2u);
  EXPECT_EQ(table.entries()[0].name, "nerve");
  EXPECT_EQ(table.entries()[1].name, "kidney_left");
  ASSERT_NE(table.Find(2), nullptr);
  EXPECT_EQ(table.Find(2)->name, "kidney_left");
  EXPECT_EQ(table.Find(2)->rgb[0], 180);
  ASSERT_NE(table.FindByName("nerve"), nullptr);
  EXPECT_EQ(table.FindByName("nerve")->id, 7);
}

TEST(LabelTableTest, MissingEntriesGiveNull) {
  const LabelTable table = NerveAndKidney();
  EXPECT_EQ(table.Find(3), nullptr);
  EXPECT_EQ(table.Find(0), nullptr);
  EXPECT_EQ(table.FindByName("Nerve"), nullptr);  // names are case-sensitive
  EXPECT_EQ(table.FindByName(""), nullptr);
}

TEST(LabelTableTest, RejectsDuplicateId) {
  LabelTable table = NerveAndKidney();
  ExpectAddThrows(&table, {7, "artery", {255, 0, 0}}, "duplicate label id 7");
}

TEST(LabelTableTest, RejectsDuplicateName) {
  LabelTable table = NerveAndKidney();
  ExpectAddThrows(&table, {9, "nerve", {0, 0, 0}}, "duplicate label name 'nerve'");
}

TEST(LabelTableTest, RejectsEmptyName) {
  LabelTable table = NerveAndKidney();
  ExpectAddThrows(&table, {9, "", {0, 0, 0}}, "empty name");
}

TEST(LabelTableTest, RejectsBackgroundId) {
  LabelTable table = NerveAndKidney();
  ExpectAddThrows(&table, {0, "background", {0, 0, 0}}, "reserved for background");
}

}  // namespace
}  // namespace hapnav::haptics
