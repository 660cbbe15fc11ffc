#pragma once
// The key tables of docs/configs.md, generated from the config descriptions themselves, so that
// the docs list every key with the default the code uses (`repmon config-docs` prints them; a
// test checks that docs/configs.md holds them unchanged).

#include <string>

namespace repmon::experiments {

/// Markdown: one table per config (task files, `repmon simulate`, the keys every study shares,
/// each study's own keys).
std::string ConfigKeyTables();

}  // namespace repmon::experiments
