#pragma once
// A gzip file written by zlib, as the tests of compressed logs need one.

#include <gtest/gtest.h>
#include <zlib.h>

#include <filesystem>
#include <string>

namespace repmon::testing {

inline void WriteGzip(const std::filesystem::path& path, const std::string& text) {
  gzFile out = gzopen(path.c_str(), "wb");
  ASSERT_NE(out, nullptr);
  ASSERT_EQ(gzwrite(out, text.data(), static_cast<unsigned>(text.size())),
            static_cast<int>(text.size()));
  ASSERT_EQ(gzclose(out), Z_OK);
}

}  // namespace repmon::testing
