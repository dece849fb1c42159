#pragma once
// Text for XML and HTML documents (the XDMF sidecar, the report page).
#include <string>
#include <string_view>

namespace silosense::io {

// `text` with & < > " replaced by their entities: safe as element text and as a double-quoted
// attribute value in XML and HTML alike.
std::string markup_escape(std::string_view text);

}  // namespace silosense::io
