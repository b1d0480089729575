// soup_access.hpp (internal): what the library reads of a soup that its users do not: the
// packed data of a test, and the per-soup cache of scene models and checks.
#pragma once

#include "polyhit/polygon_soup.hpp"
#include "polyhit/triangle_soup.hpp"

namespace polyhit::detail {

struct SoupAccess {
  template <class Soup, class Test>
  static const Prepared& prepared(const Soup& soup, Test test) {
    return soup.prepared(test);
  }
  template <class Soup>
  static SoupCache& cache(const Soup& soup) {
    return *soup.cache_;
  }
};

template <class Soup, class Test>
const Prepared& prepared(const Soup& soup, Test test) {
  return SoupAccess::prepared(soup, test);
}
template <class Soup>
SoupCache& cache_of(const Soup& soup) {
  return SoupAccess::cache(soup);
}

}  // namespace polyhit::detail
