#include <gtest/gtest.h>

#include "drivers/dxl/control_table.hpp"

using namespace capstep::dxl;

TEST(DxlControlTable, AddressesMatchEmanual) {
  const auto* g = find_control_item("goal_position");
  ASSERT_NE(g, nullptr);
  EXPECT_EQ(g->address, 116);
  EXPECT_EQ(g->size, 4);
  EXPECT_EQ(find_control_item("present_current")->address, 126);
  EXPECT_EQ(find_control_item("present_temperature")->address, 146);
  EXPECT_EQ(find_control_item("hardware_error_status")->address, 70);
  EXPECT_EQ(find_control_item("nonexistent"), nullptr);
  // Address order, no overlaps.
  const auto t = control_table();
  for (std::size_t i = 1; i < t.size(); ++i)
    EXPECT_GE(t[i].address, t[i - 1].address + t[i - 1].size) << t[i].name;
}

TEST(DxlControlTable, CloseNamesForTypos) {
  const auto names = close_control_item_names("goal_postion");
  ASSERT_FALSE(names.empty());
  EXPECT_EQ(names[0], "goal_position");
  EXPECT_EQ(close_control_item_names("temperature")[0].find("temperature") != std::string::npos,
            true);
}

TEST(DxlControlTable, ModelsAndBauds) {
  EXPECT_EQ(find_model(1030)->name, "XM430-W210");
  EXPECT_FALSE(find_model(311)->fast_read);
  EXPECT_TRUE(find_model(1100)->fast_read);
  EXPECT_EQ(baud_from_code(3), 1000000u);
  EXPECT_EQ(baud_code(4500000), 7);
  EXPECT_EQ(baud_code(12345), -1);
  EXPECT_NEAR(ticks_to_rad(3072), capstep::dxl::kPi / 2, 1e-12);
  EXPECT_NEAR(rad_to_ticks(ticks_to_rad(1234)), 1234, 1e-9);
}
