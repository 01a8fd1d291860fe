// ObjectSpec::comOffset: a centre of mass off the geometric centre (issue 14, item 4).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include <deltaarray/sim/object.hpp>

// One namespace for the whole file: the executable is a unity build (tests/CMakeLists.txt).
namespace object_com_offset_test {

using namespace deltaarray;

// The message of the invalid_argument that @p f throws ("" when it throws nothing).
template <typename F>
std::string messageOf(F&& f) {
  try {
    f();
  } catch (const deltaarray::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(ObjectComOffset, DefaultsToTheGeometricCentre) {
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.08, 0.01, 0.2);
  EXPECT_EQ(box.comOffset, Vec3::Zero());
  EXPECT_FALSE(box.hasComOffset());
  EXPECT_FALSE(ObjectSpec::disk(0.05, 0.01, 0.1).hasComOffset());
  EXPECT_TRUE(box.withComOffset(Vec3(0.0, 0.0, 1e-3)).hasComOffset());
  // Without an offset the inertia about the geometric centre is the central one, exactly.
  EXPECT_EQ(box.inertiaAboutGeometricCentre(), Mat3(box.principalInertia().asDiagonal()));
}

TEST(ObjectComOffset, WithComOffsetKeepsShapeMassAndCentralInertia) {
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.08, 0.01, 0.2);
  const ObjectSpec off = box.withComOffset(Vec3(0.01, -0.004, 0.002));
  EXPECT_EQ(off.comOffset, Vec3(0.01, -0.004, 0.002));
  EXPECT_EQ(off.sizeX, box.sizeX);
  EXPECT_EQ(off.sizeY, box.sizeY);
  EXPECT_EQ(off.thickness, box.thickness);
  EXPECT_EQ(off.mass, box.mass);
  EXPECT_EQ(off.principalInertia(), box.principalInertia());
  EXPECT_EQ(off.footprintCircumradius(), box.footprintCircumradius());
  EXPECT_EQ(box.comOffset, Vec3::Zero());  // a copy: the original keeps its centre
}

TEST(ObjectComOffset, InertiaAboutTheGeometricCentreIsTheParallelAxisShift) {
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.08, 0.01, 0.2);
  const Vec3 c(0.01, -0.004, 0.002);
  const Mat3 I = box.withComOffset(c).inertiaAboutGeometricCentre();
  const Vec3 Ic = box.principalInertia();
  const double m = box.mass;
  // Steiner term by hand: m (y^2 + z^2) on the x axis, -m x y off the diagonal, ...
  EXPECT_NEAR(I(0, 0), Ic.x() + m * (c.y() * c.y() + c.z() * c.z()), 1e-15);
  EXPECT_NEAR(I(1, 1), Ic.y() + m * (c.x() * c.x() + c.z() * c.z()), 1e-15);
  EXPECT_NEAR(I(2, 2), Ic.z() + m * (c.x() * c.x() + c.y() * c.y()), 1e-15);
  EXPECT_NEAR(I(0, 1), -m * c.x() * c.y(), 1e-15);
  EXPECT_NEAR(I(0, 2), -m * c.x() * c.z(), 1e-15);
  EXPECT_NEAR(I(1, 2), -m * c.y() * c.z(), 1e-15);
  EXPECT_EQ(I, I.transpose());
}

TEST(ObjectComOffset, AcceptsEveryOffsetInsideTheObjectEdgesIncluded) {
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.08, 0.01, 0.2);
  EXPECT_NO_THROW(box.withComOffset(Vec3(0.05, 0.04, 0.005)));  // a corner of the solid
  EXPECT_NO_THROW(box.withComOffset(Vec3(-0.01, 0.008, -0.001)));
  const ObjectSpec disk = ObjectSpec::disk(0.05, 0.01, 0.1);
  EXPECT_NO_THROW(disk.withComOffset(Vec3(0.0, -0.05, 0.0)));  // on the rim
  // An offset set by hand is checked by validate() as well.
  ObjectSpec bad = box;
  bad.comOffset = Vec3(0.2, 0.0, 0.0);
  EXPECT_THROW(bad.validate(), deltaarray::invalid_argument);
}

TEST(ObjectComOffset, RefusesANonFiniteOffsetNamingIt) {
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.08, 0.01, 0.2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Vec3& c : {Vec3(nan, 0, 0), Vec3(0, inf, 0), Vec3(0, 0, -inf)}) {
    const std::string msg = messageOf([&] { box.withComOffset(c); });
    EXPECT_NE(msg.find("ObjectSpec"), std::string::npos) << msg;
    EXPECT_NE(msg.find("comOffset (m) must be finite"), std::string::npos) << msg;
  }
}

TEST(ObjectComOffset, RefusesAnOffsetOutsideTheFootprintSayingSo) {
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.08, 0.01, 0.2);
  const std::string msg = messageOf([&] { box.withComOffset(Vec3(0.06, 0.0, 0.0)); });
  EXPECT_NE(msg.find("ObjectSpec: comOffset (m) must lie inside the footprint"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("got (0.06, 0)"), std::string::npos) << msg;
  EXPECT_NE(msg.find("0.01 m outside the 0.1 x 0.08 m cuboid footprint"), std::string::npos) << msg;
  EXPECT_THROW(box.withComOffset(Vec3(0.0, -0.0401, 0.0)), deltaarray::invalid_argument);
  // A disk's footprint is round: the box's corner is outside it.
  const ObjectSpec disk = ObjectSpec::disk(0.05, 0.01, 0.1);
  const std::string dmsg = messageOf([&] { disk.withComOffset(Vec3(0.04, 0.04, 0.0)); });
  EXPECT_NE(dmsg.find("must lie inside the footprint"), std::string::npos) << dmsg;
  EXPECT_NE(dmsg.find("disk footprint of radius 0.05 m"), std::string::npos) << dmsg;
}

TEST(ObjectComOffset, RefusesAnOffsetAboveOrBelowTheObject) {
  const ObjectSpec box = ObjectSpec::cuboid(0.1, 0.08, 0.01, 0.2);
  const std::string msg = messageOf([&] { box.withComOffset(Vec3(0.0, 0.0, -0.006)); });
  EXPECT_NE(msg.find("ObjectSpec: comOffset (m) must lie inside the object"), std::string::npos)
      << msg;
  EXPECT_NE(msg.find("|z| <= thickness / 2 = 0.005, got z = -0.006"), std::string::npos) << msg;
}

}  // namespace object_com_offset_test
