// polyhit/polyhit.hpp: the public API. The kernel bodies under polyhit/triangle/ and
// polyhit/polygon/ are public too, for those who want to instantiate them directly, but
// need xsimd; this header does not.
#pragma once

#include "polyhit/all_hits.hpp"
#include "polyhit/inside.hpp"
#include "polyhit/isa.hpp"
#include "polyhit/options.hpp"
#include "polyhit/polygon_soup.hpp"
#include "polyhit/query.hpp"
#include "polyhit/tests.hpp"
#include "polyhit/triangle_soup.hpp"
#include "polyhit/triangulate.hpp"
#include "polyhit/types.hpp"
#include "polyhit/version.hpp"
#include "polyhit/weights.hpp"
