#pragma once
/// @file escape.hpp
/// Escaping text for HTML and XML, shared by the report renderers (report layer) and the CZML
/// writer's descriptions (io), so that there is one escape for markup. Layer: io.

#include <string>
#include <string_view>

namespace acsroute {

/// `text` with &, <, >, " and ' replaced by their character references (&amp; &lt; &gt; &quot;
/// &#39;): safe in HTML and XML text and in double- or single-quoted attributes.
std::string EscapeHtml(std::string_view text);

}  // namespace acsroute
