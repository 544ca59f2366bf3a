#include "robot-agent/sim/catalogue.h"

#include <cmath>
#include <numbers>

#include "absl/strings/str_cat.h"
#include "absl/strings/str_join.h"

namespace semap::sim {
namespace {

// Surfaces. The Hokuyo loses returns on black and on mirror-like surfaces.
constexpr LaserSurface kMatte{0.0, 0.0};
constexpr LaserSurface kDark{0.45, 0.02};      // black fabric, black plastic
constexpr LaserSurface kShiny{0.35, 0.03};     // polished metal
constexpr LaserSurface kThinWire{0.25, 0.005};  // wire baskets: beams slip through

constexpr Rgb kBlue{40, 70, 180}, kBlack{25, 25, 28}, kRed{180, 30, 35}, kWood{150, 110, 70};
constexpr Rgb kCardboard{176, 136, 90}, kGrey{128, 128, 130}, kMetal{190, 192, 198};
constexpr Rgb kWhite{230, 230, 225}, kGreen{60, 130, 70}, kSkin{200, 160, 130}, kJeans{50, 70, 110};
constexpr Rgb kOrange{220, 120, 30}, kBeige{200, 185, 150}, kDarkGrey{70, 70, 75}, kYellow{225, 200, 40};

Band Slab(double z0, double z1, std::vector<Part> parts, Rgb side, Rgb top, LaserSurface s = kMatte) {
  return Band{z0, z1, std::move(parts), side, top, s};
}

std::vector<Part> FourLegs(double sx, double sy, double r) {
  return {Part::Disc(sx / 2, sy / 2, r), Part::Disc(-sx / 2, sy / 2, r), Part::Disc(-sx / 2, -sy / 2, r),
          Part::Disc(sx / 2, -sy / 2, r)};
}

std::vector<Part> ThreeLegs(double spread, double r) {
  std::vector<Part> legs;
  for (int k = 0; k < 3; ++k) {
    const double a = 2 * std::numbers::pi * k / 3;
    legs.push_back(Part::Disc(spread * std::cos(a), spread * std::sin(a), r));
  }
  return legs;
}

ObjectType Box(const std::string& name, double sx, double sy, double h, Rgb colour) {
  return {name, {Slab(0, h, {Part::Rectangle(0, 0, sx, sy)}, colour, colour)}};
}

// A chair: four thin legs, a seat, a backrest at -x.
ObjectType Chair(const std::string& name, Rgb colour, LaserSurface legs) {
  return {name,
          {Slab(0, 0.44, FourLegs(0.38, 0.38, 0.013), kBlack, kBlack, legs),
           Slab(0.44, 0.48, {Part::Rectangle(0, 0, 0.44, 0.44)}, colour, colour),
           Slab(0.48, 0.88, {Part::Rectangle(-0.2, 0, 0.04, 0.42)}, colour, colour)}};
}

ObjectType Armchair(const std::string& name, Rgb colour, LaserSurface surface) {
  return {name,
          {Slab(0, 0.42, {Part::Rectangle(0, 0, 0.78, 0.8)}, colour, colour, surface),
           Slab(0.42, 0.62, {Part::Rectangle(-0.3, 0, 0.18, 0.8), Part::Rectangle(0.08, 0.32, 0.58, 0.16),
                             Part::Rectangle(0.08, -0.32, 0.58, 0.16)},
                colour, colour, surface),
           Slab(0.62, 0.9, {Part::Rectangle(-0.3, 0, 0.18, 0.8)}, colour, colour, surface)}};
}

std::vector<ObjectType> Build() {
  std::vector<ObjectType> types;
  auto add = [&](ObjectType t) { types.push_back(std::move(t)); };
  add(Chair("chair_blue", kBlue, kMatte));
  add(Chair("chair_black", kBlack, kDark));
  add({"stool_wood", {Slab(0, 0.6, ThreeLegs(0.16, 0.015), kWood, kWood),
                      Slab(0.6, 0.64, {Part::Disc(0, 0, 0.17)}, kWood, kWood)}});
  add({"stool_metal", {Slab(0, 0.45, ThreeLegs(0.13, 0.011), kMetal, kMetal, kShiny),
                       Slab(0.45, 0.48, {Part::Disc(0, 0, 0.15)}, kDarkGrey, kDarkGrey)}});
  add(Box("box_small", 0.30, 0.22, 0.25, kCardboard));
  add(Box("box_medium", 0.40, 0.30, 0.30, kCardboard));
  add(Box("box_medium_b", 0.43, 0.32, 0.30, kCardboard));  // only a little larger than box_medium
  add(Box("box_large", 0.60, 0.40, 0.45, kCardboard));
  add({"bin_round", {Slab(0, 0.42, {Part::Disc(0, 0, 0.15)}, kGrey, kDarkGrey)}});
  add({"bin_square", {Slab(0, 0.48, {Part::Rectangle(0, 0, 0.30, 0.30)}, kWhite, kGrey)}});
  add(Armchair("armchair_black", kBlack, kDark));
  add(Armchair("armchair_red", kRed, kMatte));  // the same shape as the black one
  add({"fan_metal", {Slab(0, 0.04, {Part::Disc(0, 0, 0.2)}, kMetal, kMetal, kShiny),
                     Slab(0.04, 1.0, {Part::Disc(0, 0, 0.02)}, kMetal, kMetal, kShiny),
                     Slab(1.0, 1.35, {Part::Rectangle(0, 0, 0.12, 0.42)}, kMetal, kMetal, kShiny)}});
  // The tripod's legs lean out; at the laser's height they stand 0.25 m from the centre.
  add({"tripod", {Slab(0, 1.3, ThreeLegs(0.25, 0.01), kBlack, kBlack, kDark),
                  Slab(1.3, 1.4, {Part::Rectangle(0, 0, 0.12, 0.1)}, kBlack, kBlack)}});
  add({"luggage", {Slab(0, 0.62, {Part::Rectangle(0, 0, 0.42, 0.25)}, kBlack, kBlack, kDark),
                   Slab(0.62, 0.95, {Part::Rectangle(-0.18, 0, 0.02, 0.2)}, kDarkGrey, kDarkGrey)}});
  add({"shopping_cart", {Slab(0, 0.35, FourLegs(0.75, 0.45, 0.02), kMetal, kMetal, kShiny),
                         Slab(0.35, 0.95, {Part::Rectangle(0.05, 0, 0.85, 0.5)}, kMetal, kMetal, kThinWire)}});
  add({"vacuum_cleaner", {Slab(0, 0.3, {Part::Disc(0.05, 0, 0.16)}, kOrange, kOrange),
                          Slab(0.3, 0.9, {Part::Disc(-0.08, 0, 0.03)}, kDarkGrey, kDarkGrey)}});
  add({"screen_black", {Slab(0, 0.03, {Part::Rectangle(0, 0, 0.25, 0.3)}, kBlack, kBlack, kDark),
                        Slab(0.03, 0.9, {Part::Rectangle(0, 0, 0.04, 0.06)}, kBlack, kBlack, kDark),
                        Slab(0.9, 1.3, {Part::Rectangle(0, 0, 0.05, 0.6)}, kBlack, kDarkGrey, kDark)}});
  add({"basket_wicker", {Slab(0, 0.4, {Part::Disc(0, 0, 0.22)}, kBeige, kBeige, kThinWire)}});
  add({"plant_pot", {Slab(0, 0.35, {Part::Disc(0, 0, 0.14)}, kOrange, kWood),
                     Slab(0.35, 1.1, {Part::Disc(0, 0, 0.3)}, kGreen, kGreen)}});
  add({"table_small", {Slab(0, 0.7, FourLegs(0.5, 0.5, 0.02), kWood, kWood),
                       Slab(0.7, 0.74, {Part::Rectangle(0, 0, 0.6, 0.6)}, kWood, kWood)}});
  add({"backpack", {Slab(0, 0.45, {Part::Rectangle(0, 0, 0.22, 0.32)}, kGreen, kGreen)}});
  add({"turtlebot", {Slab(0, 0.12, {Part::Disc(0, 0, 0.18)}, kDarkGrey, kDarkGrey),
                     Slab(0.12, 0.42, ThreeLegs(0.14, 0.008), kMetal, kMetal, kShiny),
                     Slab(0.42, 0.45, {Part::Disc(0, 0, 0.17)}, kBlack, kBlack)}});
  {
    ObjectType person{"person", {}};
    person.walking = true;
    add(person);
  }
  // Small things, for tables and desks: distinct in colour and shape where the laser
  // could not tell them apart (it does not see them at all). A mug is 10 cm across, the
  // least the camera's 2 cm voxels give descriptors for (30 points).
  auto small = [&](ObjectType t) {
    t.small = true;
    types.push_back(std::move(t));
  };
  small({"mug_red", {Slab(0, 0.12, {Part::Disc(0, 0, 0.05)}, kRed, kRed)}});
  small({"mug_blue", {Slab(0, 0.12, {Part::Disc(0, 0, 0.05)}, kBlue, kBlue)}});
  small({"bottle_green", {Slab(0, 0.2, {Part::Disc(0, 0, 0.045)}, kGreen, kGreen),
                          Slab(0.2, 0.3, {Part::Disc(0, 0, 0.02)}, kGreen, kGreen)}});
  small(Box("book_yellow", 0.24, 0.17, 0.05, kYellow));
  small(Box("tea_box", 0.16, 0.10, 0.14, kOrange));
  // Static furniture: part of the building, never moved by a scenario.
  auto furniture = [&](ObjectType t) {
    t.movable = false;
    types.push_back(std::move(t));
  };
  auto with_top = [](ObjectType t, double height, double length, double width) {
    t.top_height_m = height;
    t.top_length_m = length;
    t.top_width_m = width;
    return t;
  };
  furniture(with_top({"table", {Slab(0, 0.72, FourLegs(1.3, 0.7, 0.03), kWood, kWood),
                                Slab(0.72, 0.76, {Part::Rectangle(0, 0, 1.4, 0.8)}, kWood, kWood)}},
                     0.76, 1.4, 0.8));
  furniture(Box("shelf", 0.8, 0.35, 1.8, kWhite));
  furniture(Box("wardrobe", 1.0, 0.6, 2.0, kBeige));
  // Seat 0.85 deep along x and 1.9 long along y, the back at -x (against the wall).
  furniture({"sofa", {Slab(0, 0.45, {Part::Rectangle(0, 0, 0.85, 1.9)}, kGrey, kGrey),
                      Slab(0.45, 0.85, {Part::Rectangle(-0.33, 0, 0.2, 1.9)}, kGrey, kGrey)}});
  furniture(Box("bed", 2.0, 1.4, 0.5, kWhite));
  furniture(with_top(Box("kitchen_counter", 2.0, 0.6, 0.9, kWhite), 0.9, 2.0, 0.6));
  furniture(with_top({"desk", {Slab(0, 0.72, {Part::Rectangle(0, 0.55, 0.6, 0.1), Part::Rectangle(0, -0.55, 0.6, 0.1)},
                                    kWhite, kWhite),
                               Slab(0.72, 0.75, {Part::Rectangle(0, 0, 0.7, 1.2)}, kWhite, kWhite)}},
                     0.75, 0.7, 1.2));
  furniture(Box("door_panel", 0.04, 0.8, 2.0, kWood));
  // Building structure that stands in the open: a square column, an office screen.
  furniture(Box("pillar", 0.4, 0.4, 2.5, kGrey));
  furniture(Box("partition", 1.6, 0.05, 1.5, kGrey));
  return types;
}

}  // namespace

double ObjectType::Reach() const {
  if (walking) return 0.4;
  double reach = 0.0;
  for (const Band& band : bands) {
    for (const Part& part : band.parts) reach = std::max(reach, part.Reach());
  }
  return reach;
}

std::vector<Band> ShapeAt(const ObjectType& type, double t) {
  if (!type.walking) return type.bands;
  // Legs 0.2 m apart across the walking direction, swinging +-0.25 m in antiphase.
  const double swing = 0.25 * std::sin(2 * std::numbers::pi * 0.9 * t);
  return {Slab(0, 0.85, {Part::Disc(swing, 0.1, 0.06), Part::Disc(-swing, -0.1, 0.06)}, kJeans, kJeans),
          Slab(0.85, 1.45, {Part::Rectangle(0, 0, 0.25, 0.42)}, kBlue, kBlue),
          Slab(1.45, 1.72, {Part::Disc(0, 0, 0.1)}, kSkin, kSkin)};
}

const std::vector<ObjectType>& Catalogue() {
  static const std::vector<ObjectType> kCatalogue = Build();
  return kCatalogue;
}

absl::StatusOr<const ObjectType*> FindType(const std::string& name) {
  for (const ObjectType& type : Catalogue()) {
    if (type.name == name) return &type;
  }
  std::vector<std::string> names;
  for (const ObjectType& type : Catalogue()) names.push_back(type.name);
  return absl::NotFoundError(
      absl::StrCat("unknown object type '", name, "'; known types: ", absl::StrJoin(names, ", ")));
}

std::vector<std::string> MovableTypeNames() {
  std::vector<std::string> names;
  for (const ObjectType& type : Catalogue()) {
    if (type.movable && !type.small) names.push_back(type.name);
  }
  return names;
}

std::vector<std::string> SmallTypeNames() {
  std::vector<std::string> names;
  for (const ObjectType& type : Catalogue()) {
    if (type.small) names.push_back(type.name);
  }
  return names;
}

}  // namespace semap::sim
