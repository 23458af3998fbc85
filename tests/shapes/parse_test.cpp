// parse_reference: accepted forms, round trip of spec(), and the error table.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

#include "core/shapes/implicit_surface.h"
#include "core/shapes/reference_surfaces.h"
#include "core/util/errors.h"

namespace remesh::shapes {
namespace {

TEST(ParseReference, DefaultsAndExplicitParameters) {
  EXPECT_EQ(parse_reference("sphere")->spec(), "sphere:r=1");
  EXPECT_EQ(parse_reference("torus")->spec(), "torus:R=1,r=0.3");
  EXPECT_EQ(parse_reference("ellipsoid")->spec(), "ellipsoid:a=1,b=2,c=3");
  EXPECT_EQ(parse_reference("harmonic")->spec(), "harmonic:eps=0.5");
  EXPECT_EQ(parse_reference("sphere:r=2.5")->spec(), "sphere:r=2.5");
  EXPECT_EQ(parse_reference("torus:r=0.25")->spec(), "torus:R=1,r=0.25");
  EXPECT_EQ(parse_reference("ellipsoid:c=8,a=1.5")->spec(), "ellipsoid:a=1.5,b=2,c=8");
  EXPECT_EQ(parse_reference("harmonic:eps=0")->spec(), "harmonic:eps=0");
  EXPECT_EQ(parse_reference(" torus: R = 2 , r = 0.5 ")->spec(), "torus:R=2,r=0.5");
  const auto t = parse_reference("torus:R=1.5,r=0.2");
  const auto* torus = dynamic_cast<const Torus*>(t.get());
  ASSERT_NE(torus, nullptr);
  EXPECT_EQ(torus->major_radius(), 1.5);
  EXPECT_EQ(torus->minor_radius(), 0.2);
}

TEST(ParseReference, SpecRoundTrips) {
  for (const char* spec :
       {"sphere:r=0.1", "torus:R=1,r=0.3", "ellipsoid:a=1,b=2,c=3", "harmonic:eps=0.5",
        "sphere:r=0.30000000000000004", "ellipsoid:a=1e-05,b=123456.789,c=3"}) {
    const auto s = parse_reference(spec);
    EXPECT_EQ(s->spec(), spec);
    EXPECT_EQ(parse_reference(s->spec())->spec(), s->spec());
  }
}

struct BadSpec {
  const char* spec;
  const char* message_part;
};

TEST(ParseReference, ErrorsNameTheBadPart) {
  const BadSpec table[] = {
      {"cube", "unknown shape 'cube'"},
      {"", "unknown shape ''"},
      {"Sphere:r=1", "unknown shape 'Sphere'"},
      {"sphere:R=1", "unknown parameter 'R' for sphere (expected r)"},
      {"torus:R=1,x=2", "unknown parameter 'x' for torus (expected R, r)"},
      {"sphere:r=abc", "bad number 'abc' for parameter 'r'"},
      {"sphere:r=1x", "bad number '1x'"},
      {"sphere:r=", "bad number ''"},
      {"sphere:r=nan", "bad number 'nan'"},
      {"sphere:r=inf", "bad number 'inf'"},
      {"sphere:r", "parameter 'r' is not of the form name=value"},
      {"sphere:", "empty parameter list"},
      {"sphere:r=1,", "parameter '' is not of the form"},
      {"sphere:r=1,r=2", "parameter 'r' given twice"},
      {"sphere:r=0", "r must be a finite positive radius (got 0)"},
      {"sphere:r=-2", "r must be a finite positive radius (got -2)"},
      {"torus:R=1,r=1", "r must be smaller than R (got R=1, r=1)"},
      {"torus:R=1,r=1.5", "r must be smaller than R"},
      {"torus:R=-1", "R must be a finite positive radius"},
      {"ellipsoid:b=0", "b must be a finite positive radius"},
      {"harmonic:eps=3", "|eps| < 2.5"},
  };
  for (const auto& [spec, part] : table) {
    try {
      parse_reference(spec);
      ADD_FAILURE() << "no error for '" << spec << "'";
    } catch (const InvalidInput& e) {
      EXPECT_THAT(e.what(), ::testing::HasSubstr(part)) << spec;
      EXPECT_THAT(e.what(), ::testing::HasSubstr("reference surface '" + std::string(spec) + "'"));
    }
  }
}

TEST(ReferenceSurfaces, ConstructorsValidate) {
  EXPECT_THROW(Sphere(0.0), InvalidInput);
  EXPECT_THROW(Torus(0.3, 1.0), InvalidInput);
  EXPECT_THROW(Ellipsoid(1, 2, -3), InvalidInput);
  EXPECT_THROW(HarmonicSurface(std::nan("")), InvalidInput);
}

}  // namespace
}  // namespace remesh::shapes
