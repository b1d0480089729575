// polyhit fuzz --replay FILE: rerun every reproducer in FILE and print the diagnosis.
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>

#include "embree/embree_scene.hpp"
#include "exact/oracle.hpp"
#include "fuzz.hpp"
#include "polyhit/polyhit.hpp"
#include "polyhit/polygon/crossing.hpp"
#include "polyhit/triangle/barycentric.hpp"
#include "polyhit/triangle/halfspace.hpp"
#include "polyhit/triangle/moller_trumbore.hpp"
#include "polyhit/triangle/watertight.hpp"
#include "polyhit/simd/ray_axis.hpp"
#include "scenes/scenes.hpp"

namespace polyhit::fuzz {

namespace {

struct Entry {
  std::string prims, test, isa, workload, why;
  exact::Ray ray{};
  std::vector<std::uint32_t> ids;
  scenes::Mesh mesh;
};

float num(const std::string& s) { return std::strtof(s.c_str(), nullptr); }

std::vector<Entry> read(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw Error(path + ": cannot open the file");
  std::vector<Entry> out;
  std::string line;
  std::size_t n = 0;
  Entry e;
  bool open = false;
  while (std::getline(in, line)) {
    ++n;
    std::istringstream ls(line);
    std::string key;
    if (!(ls >> key)) {
      if (open) out.push_back(e), e = Entry{}, open = false;
      continue;
    }
    open = true;
    if (key == "polyhit-repro") continue;
    if (key == "prims") ls >> e.prims;
    else if (key == "test") ls >> e.test;
    else if (key == "isa") ls >> e.isa;
    else if (key == "workload") ls >> e.workload;
    else if (key == "why") ls >> e.why;
    else if (key == "ray") {
      std::string v[8];
      for (auto& s : v) ls >> s;
      if (!ls) throw Error(path + ":" + std::to_string(n) + ": a ray needs 8 values");
      e.ray = {{num(v[0]), num(v[1]), num(v[2])}, {num(v[3]), num(v[4]), num(v[5])}, num(v[6]), num(v[7])};
    } else if (key == "prim") {
      std::uint32_t id;
      std::size_t count;
      ls >> id >> count;
      std::vector<std::uint32_t> face;
      for (std::size_t k = 0; k < count; ++k) {
        std::string x, y, z;
        ls >> x >> y >> z;
        face.push_back(static_cast<std::uint32_t>(e.mesh.positions.size()));
        e.mesh.positions.push_back({num(x), num(y), num(z)});
      }
      if (!ls) throw Error(path + ":" + std::to_string(n) + ": a malformed prim line");
      e.mesh.add_face(face);
      e.ids.push_back(id);
    } else {
      throw Error(path + ":" + std::to_string(n) + ": unknown key '" + key + "'");
    }
  }
  if (open) out.push_back(e);
  return out;
}

// Our scalar kernel's own numbers for one triangle: the candidate it builds (t and the
// unnormalised U, V, den), straight from the kernel body at width 1.
struct OneTri {
  const float* f;
  float operator()(int i) const { return f[i]; }
};

template <class Method>
std::string our_numbers(const std::array<Vec3, 3>& tri, const exact::Ray& r) {
  using A = simd::scalar_arch;
  float data[32];
  const int key = Method::pack(tri, data);
  simd::RayLanes<A> ray{{r.o.x, r.o.y, r.o.z}, {r.d.x, r.d.y, r.d.z}, r.tnear, r.tfar};
  const auto rd = Method::prepare(ray, simd::ray_axis_key(r.d.x, r.d.y, r.d.z));
  simd::Candidate<A> c{};
  const bool hit = Method::template test<false, A>(true, rd, OneTri{data}, key, c);
  std::ostringstream s;
  s << std::hexfloat << "ours (scalar): " << (hit ? "hit" : "miss") << ", t " << c.t << ", U " << c.U << ", V " << c.V
    << ", den " << c.den << std::defaultfloat << " (u " << c.U / c.den << ", v " << c.V / c.den << ")";
  return s.str();
}

std::string our_numbers(const std::string& test, const std::array<Vec3, 3>& tri, const exact::Ray& r) {
  if (test == "watertight") return our_numbers<triangle::Watertight>(tri, r);
  if (test == "moller_trumbore") return our_numbers<triangle::MollerTrumbore>(tri, r);
  if (test == "barycentric") return our_numbers<triangle::Barycentric>(tri, r);
  return our_numbers<triangle::Halfspace>(tri, r);
}

}  // namespace

int replay(const Args& a) {
  const auto entries = read(a.replay);
  embree::init_device(a.embree_isa);
  for (const Entry& e : entries) {
    std::cout << "== " << e.prims << " " << e.test << " on " << e.isa << ", workload " << e.workload << ": " << e.why
              << "\n   ray o = (" << e.ray.o.x << ", " << e.ray.o.y << ", " << e.ray.o.z << ") d = (" << e.ray.d.x
              << ", " << e.ray.d.y << ", " << e.ray.d.z << ") t in [" << e.ray.tnear << ", " << e.ray.tfar << "]\n";
    scenes::RaySet rays;
    rays.add(e.ray.o, e.ray.d, e.ray.tnear, e.ray.tfar);
    const bool polygons = e.prims == "polygons";
    for (Isa isa : supported_isas()) {
      float t, u, v;
      std::uint32_t prim, fan = 0;
      const HitView h{&t, &u, &v, &prim, 1, &fan};
      if (polygons) {
        PolygonOptions o;
        o.test = *parse_test<PolygonTest>(e.test), o.isa = isa;
        intersect(PolygonSoup(e.mesh.positions, e.mesh.offsets, e.mesh.indices), rays.view(), h, o);
      } else {
        TriangleOptions o;
        o.test = *parse_test<TriangleTest>(e.test), o.isa = isa;
        intersect(TriangleSoup(e.mesh.positions, e.mesh.indices), rays.view(), h, o);
      }
      std::cout << "   polyhit " << to_string(isa) << ": "
                << (prim == no_hit ? std::string("miss") : "prim " + std::to_string(e.ids[prim])) << std::hexfloat
                << ", t " << t << ", u " << u << ", v " << v << std::defaultfloat << "\n";
    }
    for (embree::Mode m : {embree::Mode::normal, embree::Mode::robust}) {
      const embree::Scene s(e.mesh, polygons ? embree::Shape::polygons : embree::Shape::triangles, m);
      float t, u, v;
      std::uint32_t prim;
      s.intersect(rays.view(), {&t, &u, &v, &prim, 1}, embree::Api::one);
      std::cout << "   embree " << embree::to_string(m) << ": "
                << (prim == no_hit ? std::string("miss") : "prim " + std::to_string(e.ids[prim])) << std::hexfloat
                << ", t " << t << std::defaultfloat << "\n";
    }
    for (std::size_t f = 0; f < e.mesh.faces(); ++f) {
      const auto poly = e.mesh.face(f);
      std::cout << "   prim " << e.ids[f] << ":\n";
      if (!polygons) {
        const std::array<Vec3, 3> tri{poly[0], poly[1], poly[2]};
        std::cout << "     " << our_numbers(e.test, tri, e.ray) << "\n     " << exact::describe_triangle(tri, e.ray) << "\n";
      } else {
        const PolygonSoup s(e.mesh.positions, e.mesh.offsets, e.mesh.indices);
        std::cout << "     " << exact::describe_polygon({poly, s.normal(f), s.plane_point(f)}, e.ray) << "\n";
      }
    }
  }
  std::cout << entries.size() << " reproducers replayed\n";
  return 0;
}

}  // namespace polyhit::fuzz
