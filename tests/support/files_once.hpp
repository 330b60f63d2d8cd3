#pragma once
// A GoogleTest fixture whose files are written once for the whole suite into a temporary
// folder, for suites whose tests all read the same written files. `Derived` names the folder
// (static constexpr const char* kTag) and writes them (static Files write(const path&)).
#include <gtest/gtest.h>

#include <filesystem>

#include "support/support.hpp"

namespace fingerforge::test {

template <class Derived, class Files>
class FilesOnceTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new TempDir(Derived::kTag);
    files_ = new Files(Derived::write(dir_->path()));
  }
  static void TearDownTestSuite() {
    delete files_;
    delete dir_;
    files_ = nullptr;
    dir_ = nullptr;
  }
  static inline TempDir* dir_ = nullptr;
  static inline Files* files_ = nullptr;
};

}  // namespace fingerforge::test
