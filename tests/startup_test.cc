// What process start-up no longer does, checked here instead: every registered block type's
// description is whole, with every default valid YAML (kit::CheckInfo). Registration itself
// checks only the shape, since parsing every default cost half of `wiresim --version`.
#include <gtest/gtest.h>

#include "blocks/kit.h"
#include "engine/block_registry.h"

namespace wiresim {
namespace {

TEST(Startup, EveryRegisteredTypeHasDefaultsThatAreYaml) {
  const std::vector<const BlockTypeInfo*> types = BlockRegistry::Global().All();
  ASSERT_GT(types.size(), 40u);
  for (const BlockTypeInfo* info : types) {
    if (info->structural) continue;
    EXPECT_NO_THROW(kit::CheckInfo(*info)) << info->name;
  }
}

}  // namespace
}  // namespace wiresim
