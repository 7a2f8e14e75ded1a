// fmt's implementation, compiled once for all of yawlab (library yawlab_fmt). Debian ships fmt as
// a shared library, which would bring libstdc++ and libgcc_s back into `yawlab simulate`'s start,
// and header-only its implementation is compiled again in every source that formats (4 s each at
// -O3). Everything else includes the fmt headers without FMT_HEADER_ONLY and links this.
#include <fmt/format-inl.h>

// The two templates format.h declares extern for char.
FMT_BEGIN_NAMESPACE
namespace detail {
template auto thousands_sep_impl<char>(locale_ref) -> thousands_sep_result<char>;
template auto decimal_point_impl<char>(locale_ref) -> char;
}  // namespace detail
FMT_END_NAMESPACE
