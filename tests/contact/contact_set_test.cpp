// SPDX-License-Identifier: MIT
// SPDX-FileCopyrightText: cordem developers
#include "contact/contact_set.hpp"

#include <gtest/gtest.h>

namespace cordem::contact {
namespace {

TEST(ContactSet, ARowWrittenAndReadBackIsTheSameContact) {
  Contact c;
  c.sphere_a = 3, c.sphere_b = 9, c.wall = 2;
  c.tangential_overlap = Vec3(1, 2, 3);
  c.normal = Vec3(0, 0, 1);
  c.overlap = 4;
  c.point = Vec3(5, 6, 7);
  c.normal_elastic = 8, c.normal_damping = 9, c.normal_stiffness = 10, c.normal_damping_coefficient = 11;
  c.damping_mass = 12;
  c.tangential = Vec3(13, 14, 15);
  c.relative_velocity = Vec3(16, 17, 18);
  c.torque_a = Vec3(19, 20, 21);
  c.torque_b = Vec3(22, 23, 24);
  c.sliding = true;
  ContactSet set;
  set.push_back(Contact{});
  set.push_back(c);
  ASSERT_EQ(set.size(), 2u);
  const Contact r = set.get(1);
  EXPECT_EQ(r.sphere_a, 3u);
  EXPECT_EQ(r.sphere_b, 9u);
  EXPECT_EQ(r.wall, 2);
  EXPECT_TRUE(set.is_wall(1));
  EXPECT_FALSE(set.is_wall(0));
  EXPECT_EQ(r.tangential_overlap, c.tangential_overlap);
  EXPECT_EQ(r.normal, c.normal);
  EXPECT_EQ(r.overlap, c.overlap);
  EXPECT_EQ(r.point, c.point);
  EXPECT_EQ(r.normal_elastic, c.normal_elastic);
  EXPECT_EQ(r.normal_damping, c.normal_damping);
  EXPECT_EQ(r.normal_stiffness, c.normal_stiffness);
  EXPECT_EQ(r.normal_damping_coefficient, c.normal_damping_coefficient);
  EXPECT_EQ(r.damping_mass, c.damping_mass);
  EXPECT_EQ(r.tangential, c.tangential);
  EXPECT_EQ(r.relative_velocity, c.relative_velocity);
  EXPECT_EQ(r.torque_a, c.torque_a);
  EXPECT_EQ(r.torque_b, c.torque_b);
  EXPECT_TRUE(r.sliding);
  // The force on a is the normal and tangential parts together.
  EXPECT_EQ(r.force_on_a(), Vec3(13, 14, 15 + 17));
  // Resizing keeps the rows that stay.
  set.resize(3);
  EXPECT_EQ(set.get(1).point, c.point);
  EXPECT_EQ(set.get(2).sphere_a, 0u);
}

}  // namespace
}  // namespace cordem::contact
