#pragma once
// The key tables of docs/config-reference.md, generated from the field tables of the
// table-driven sections (core/ConfigFields.h): the page holds each between
// "<!-- generated: PATH -->" and "<!-- end generated -->"; the prose around them is written by
// hand. `softpath config-reference PAGE` checks the page (a test runs it), `--write` updates it.
#include <string>
#include <vector>

namespace softpath::experiments {

// The dotted paths of the table-driven sections, in page order.
std::vector<std::string> referenceSections();

// The generated Markdown table of one section (header, the section's row, one row per key).
std::string referenceTable(const std::string& path);

// `page` with every generated block replaced by its current table; `stale` gets the sections
// whose block differed. Throws core::InputError when a section's markers are missing.
std::string updateReference(const std::string& page, std::vector<std::string>& stale);

// The hidden subcommand: 0 when PAGE is current (or was written), 1 when it is stale, 2 bad input.
int configReferenceCommand(const std::string& page_path, bool write);

}  // namespace softpath::experiments
