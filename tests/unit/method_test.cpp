// The method table (lighting/method.cpp): every method has one row, names
// parse back to their method, and the lists read from it say what the
// command line, bench and the API were written to say.
#include <set>
#include <string>

#include <gtest/gtest.h>

#include "lucent/lucent.hpp"
#include "lighting/method.hpp"

namespace {

using namespace lucent::render;

TEST(Methods, EveryMethodHasOneRowAndItsNameParsesBack) {
  std::set<Method> seen;
  std::set<std::string> names;
  for (const MethodInfo& m : methods()) {
    EXPECT_TRUE(seen.insert(m.method).second) << m.name << " has two rows";
    EXPECT_TRUE(names.insert(m.name).second) << m.name << " is two methods' name";
    EXPECT_EQ(parseMethod(m.name), m.method) << m.name;
    EXPECT_EQ(&methodInfo(m.method), &m) << m.name;
    EXPECT_STREQ(methodName(m.method), m.name);
  }
  // The enumerators run from unlit to volume; each has its row.
  for (int i = int(Method::unlit); i <= int(Method::volume); ++i)
    EXPECT_TRUE(seen.count(Method(i))) << "Method(" << i << ") has no row";
  EXPECT_EQ(seen.size(), std::size_t(int(Method::volume) + 1));
  EXPECT_FALSE(parseMethod("aut"));
  EXPECT_EQ(parseMethod("auto"), Method::automatic);
}

// The renderer makes one unit of each kind, 0 to kMethodUnitKinds, and
// draws each method with its row's: every row's unit is one it makes, every
// unit draws some method, and the families share theirs.
TEST(Methods, EveryMethodsUnitIsMade) {
  std::set<int> used;
  for (const MethodInfo& m : methods()) {
    EXPECT_GE(int(m.unit), 0) << m.name;
    EXPECT_LT(int(m.unit), kMethodUnitKinds) << m.name;
    used.insert(int(m.unit));
    EXPECT_EQ(m.unit == MethodUnitKind::planned, m.planned) << m.name;
  }
  EXPECT_EQ(used.size(), std::size_t(kMethodUnitKinds));
  EXPECT_EQ(methodInfo(Method::reference_mediump).unit, methodInfo(Method::reference).unit);
}

TEST(Methods, ListsAreReadFromTheTable) {
  EXPECT_EQ(methodNames(), "unlit, reference, reference_mediump, vertex, modulate, accumulate, multi, merged, "
                           "radial, volume, auto");
  std::vector<std::string> planned, maps;
  for (const MethodInfo& m : methods()) {
    if (m.planned) planned.push_back(m.name);
    if (m.light_maps) maps.push_back(m.name);
  }
  EXPECT_EQ(planned, (std::vector<std::string>{"multi", "merged", "radial", "volume", "auto"}));
  EXPECT_EQ(maps, (std::vector<std::string>{"modulate", "accumulate", "multi", "merged", "radial", "volume", "auto"}));
  EXPECT_TRUE(isPlanned(Method::automatic));
  EXPECT_FALSE(isPlanned(Method::accumulate));
  EXPECT_FALSE(usesLightMaps(Method::reference));
  const std::vector<Method> lit = litMethods();
  EXPECT_EQ(lit.size(), methods().size() - 2) << "every method but unlit and reference";
  EXPECT_EQ(lit.front(), Method::reference_mediump);
  EXPECT_EQ(lit.back(), Method::automatic);
  // The API's names are the table's.
  const std::vector<std::string> api = lucent::methodNames();
  ASSERT_EQ(api.size(), methods().size());
  for (std::size_t i = 0; i < api.size(); ++i) EXPECT_EQ(api[i], methods()[i].name);
}

}  // namespace
