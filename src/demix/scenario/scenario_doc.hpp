// The key tables of docs/scenario.md (and docs/contact-laws.md), generated
// from the descriptions in scenario.hpp and contact/*.hpp. A document marks
// each generated table with two comment lines,
//
//   <!-- key table simulation (generated: demix validate --update-key-tables FILE) -->
//   ...
//   <!-- end of key table -->
//
// and `demix validate --update-key-tables FILE...` rewrites what lies between
// them. A unit test fails when a committed document differs from what it
// would write (tests/unit/scenario/scenario_doc_test.cpp).
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace demix {

/// The tables there are: one per section ("simulation", ..., "body", ...,
/// "output"), then one per contact law ("law.paper", ...).
std::vector<std::string> key_table_names();

/// The markdown table of `name` (a row per key: key, default, unit, where the
/// default comes from, meaning). Throws std::invalid_argument for an unknown name.
std::string key_table(std::string_view name);

/// `markdown` with each marked table replaced by its current version, and the
/// names of the tables it holds. Throws std::invalid_argument for an unknown
/// name or a table without its end line.
std::string with_key_tables(std::string_view markdown, std::vector<std::string>* names = nullptr);

}  // namespace demix
