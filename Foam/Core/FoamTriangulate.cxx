#include "FoamTriangulate.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <cstdint>
#include <unordered_map>
#include <utility>

namespace foam
{

namespace
{
using K = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<int, K>;
using Fbi = CGAL::Triangulation_face_base_with_info_2<int, K>; // nesting level, -1 unset
using Fb = CGAL::Constrained_triangulation_face_base_2<K, Fbi>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
// Crossing constraints throw instead of adding points: the polygon is then not simple.
using CDT = CGAL::Constrained_Delaunay_triangulation_2<K, Tds,
  CGAL::No_constraint_intersection_requiring_constructions_tag>;

void Fan(std::size_t n, std::vector<std::array<int, 3>>& triangles)
{
  triangles.clear();
  for (std::size_t k = 1; k + 1 < n; ++k)
  {
    triangles.push_back({ 0, static_cast<int>(k), static_cast<int>(k + 1) });
  }
}
/**
 * Ear clipping for small polygons (a few times faster than a triangulation object): an ear is a
 * strictly left turn with no non-convex point inside or on its triangle, which makes its
 * diagonal interior in a simple polygon. False when no ear is left (a polygon that is not simple,
 * or collinear points in an order ear clipping cannot take): the caller triangulates then.
 */
bool EarClip(const std::vector<Vec2>& polygon, std::vector<std::array<int, 3>>& triangles)
{
  const int n = static_cast<int>(polygon.size());
  std::vector<K::Point_2> p;
  p.reserve(polygon.size());
  for (const Vec2& v : polygon)
  {
    p.emplace_back(v.x, v.y);
  }
  std::vector<int> prev(n), next(n);
  for (int k = 0; k < n; ++k)
  {
    prev[k] = (k + n - 1) % n;
    next[k] = (k + 1) % n;
  }
  // Reflex or flat (collinear) points: the only ones that can lie in a candidate ear.
  std::vector<char> notConvex(n);
  auto update = [&](int k) {
    notConvex[k] = CGAL::orientation(p[prev[k]], p[k], p[next[k]]) != CGAL::LEFT_TURN;
  };
  for (int k = 0; k < n; ++k)
  {
    update(k);
  }
  // The list of non-convex points only shrinks (clipping never makes a convex point reflex).
  std::vector<int> suspects;
  for (int k = 0; k < n; ++k)
  {
    if (notConvex[k])
    {
      suspects.push_back(k);
    }
  }
  std::vector<char> gone(n, 0);
  auto isEar = [&](int k) {
    if (notConvex[k])
    {
      return false;
    }
    const int a = prev[k], c = next[k];
    // Only points in the triangle's box can be in it (a plain comparison before the predicates).
    const double x0 = std::min({ polygon[a].x, polygon[k].x, polygon[c].x });
    const double x1 = std::max({ polygon[a].x, polygon[k].x, polygon[c].x });
    const double y0 = std::min({ polygon[a].y, polygon[k].y, polygon[c].y });
    const double y1 = std::max({ polygon[a].y, polygon[k].y, polygon[c].y });
    for (int j : suspects)
    {
      const Vec2& q = polygon[j];
      if (q.x >= x0 && q.x <= x1 && q.y >= y0 && q.y <= y1 && !gone[j] && notConvex[j] &&
        j != a && j != k && j != c &&
        CGAL::orientation(p[a], p[k], p[j]) != CGAL::RIGHT_TURN &&
        CGAL::orientation(p[k], p[c], p[j]) != CGAL::RIGHT_TURN &&
        CGAL::orientation(p[c], p[a], p[j]) != CGAL::RIGHT_TURN)
      {
        return false;
      }
    }
    return true;
  };
  triangles.clear();
  // Ears taken alternately on either side of the last diagonal, as a zig-zag takes them: the
  // triangles then follow each other as a strip does (fewer degenerate joins in TriangleStrip).
  int remaining = n, at = 0, tried = 0;
  bool aheadNext = true;
  while (remaining > 3)
  {
    if (tried > remaining)
    {
      return false;
    }
    if (!isEar(at))
    {
      at = next[at];
      ++tried;
      continue;
    }
    const int a = prev[at], c = next[at];
    triangles.push_back({ a, at, c });
    next[a] = c;
    prev[c] = a;
    gone[at] = 1;
    --remaining;
    update(a);
    update(c);
    if (suspects.size() > 8 && 2 * remaining < static_cast<int>(suspects.size()))
    {
      suspects.erase(std::remove_if(suspects.begin(), suspects.end(),
                       [&](int j) { return gone[j] || !notConvex[j]; }),
        suspects.end());
    }
    const int first = aheadNext ? c : a, second = aheadNext ? a : c;
    at = isEar(first) ? first : second;
    aheadNext = at == first ? !aheadNext : aheadNext;
    tried = 0;
  }
  if (CGAL::orientation(p[prev[at]], p[at], p[next[at]]) != CGAL::LEFT_TURN)
  {
    return false;
  }
  triangles.push_back({ prev[at], at, next[at] });
  return true;
}
} // namespace

bool TriangulatePolygon(const std::vector<Vec2>& polygon, std::vector<std::array<int, 3>>& triangles)
{
  const std::size_t n = polygon.size();
  triangles.clear();
  if (n < 3)
  {
    return false;
  }
  auto point = [&](std::size_t k) { return K::Point_2(polygon[k % n].x, polygon[k % n].y); };
  bool convex = true;
  for (std::size_t k = 0; k < n && convex; ++k)
  {
    convex = CGAL::orientation(point(k), point(k + 1), point(k + 2)) != CGAL::RIGHT_TURN;
  }
  if (convex)
  {
    // Zig-zag 0, 1, n-1, 2, n-2, ...: every triangle counter-clockwise, none crossing.
    int lo = 1, hi = static_cast<int>(n) - 1;
    int a = 0, b = lo, c = hi;
    triangles.push_back({ a, b, c });
    bool advanceLow = true;
    while (hi - lo > 1)
    {
      if (advanceLow)
      {
        ++lo;
        triangles.push_back({ c, b, lo }); // (hi, lo-1, lo)
        b = lo;
      }
      else
      {
        --hi;
        triangles.push_back({ c, b, hi }); // (hi+1, lo, hi)
        c = hi;
      }
      advanceLow = !advanceLow;
    }
    return true;
  }
  if (n <= 512 && EarClip(polygon, triangles))
  {
    return true;
  }

  triangles.clear();
  CDT cdt;
  std::vector<CDT::Vertex_handle> vertex(n);
  try
  {
    for (std::size_t k = 0; k < n; ++k)
    {
      vertex[k] = cdt.insert(point(k));
      vertex[k]->info() = static_cast<int>(k);
    }
    if (cdt.number_of_vertices() != n)
    {
      Fan(n, triangles);
      return false; // two points coincide
    }
    for (std::size_t k = 0; k < n; ++k)
    {
      cdt.insert_constraint(vertex[k], vertex[(k + 1) % n]);
    }
  }
  catch (const CDT::Intersection_of_constraints_exception&)
  {
    Fan(n, triangles);
    return false;
  }
  // Nesting levels: 0 outside; crossing a constraint adds one. Inside a simple polygon: 1.
  for (auto f = cdt.all_faces_begin(); f != cdt.all_faces_end(); ++f)
  {
    f->info() = -1;
  }
  std::vector<std::pair<CDT::Face_handle, int>> queue;
  std::vector<std::pair<CDT::Face_handle, int>> next;
  queue.emplace_back(cdt.infinite_face(), 0);
  while (!queue.empty())
  {
    next.clear();
    for (std::size_t q = 0; q < queue.size(); ++q)
    {
      // Flood the level through unconstrained edges; constrained ones seed the next level.
      std::vector<CDT::Face_handle> flood{ queue[q].first };
      const int level = queue[q].second;
      while (!flood.empty())
      {
        CDT::Face_handle f = flood.back();
        flood.pop_back();
        if (f->info() != -1)
        {
          continue;
        }
        f->info() = level;
        for (int i = 0; i < 3; ++i)
        {
          CDT::Face_handle g = f->neighbor(i);
          if (g->info() == -1)
          {
            if (cdt.is_constrained(CDT::Edge(f, i)))
            {
              next.emplace_back(g, level + 1);
            }
            else
            {
              flood.push_back(g);
            }
          }
        }
      }
    }
    queue.swap(next);
  }
  for (auto f = cdt.finite_faces_begin(); f != cdt.finite_faces_end(); ++f)
  {
    if (f->info() % 2 == 1)
    {
      // CGAL's faces are counter-clockwise.
      triangles.push_back({ f->vertex(0)->info(), f->vertex(1)->info(), f->vertex(2)->info() });
    }
  }
  if (triangles.size() != n - 2)
  {
    Fan(n, triangles);
    return false; // not a simple polygon (it touched itself)
  }
  return true;
}

std::vector<int> TriangleStrip(const std::vector<std::array<int, 3>>& triangles)
{
  std::vector<int> s;
  const std::size_t nt = triangles.size();
  if (nt == 0)
  {
    return s;
  }
  auto key = [](int a, int b) {
    if (a > b)
    {
      std::swap(a, b);
    }
    return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(a)) << 32) |
      static_cast<std::uint32_t>(b);
  };
  std::unordered_map<std::uint64_t, std::array<int, 2>> edgeTriangles;
  edgeTriangles.reserve(3 * nt);
  for (std::size_t t = 0; t < nt; ++t)
  {
    for (int r = 0; r < 3; ++r)
    {
      auto it = edgeTriangles.try_emplace(key(triangles[t][r], triangles[t][(r + 1) % 3]),
        std::array<int, 2>{ -1, -1 }).first;
      (it->second[0] < 0 ? it->second[0] : it->second[1]) = static_cast<int>(t);
    }
  }
  auto across = [&](int t, int a, int b) {
    const auto& e = edgeTriangles[key(a, b)];
    return e[0] == t ? e[1] : e[0];
  };
  auto counterClockwise = [&](int t, int a, int b, int c) {
    const auto& T = triangles[t];
    for (int r = 0; r < 3; ++r)
    {
      if (T[r] == a && T[(r + 1) % 3] == b && T[(r + 2) % 3] == c)
      {
        return true;
      }
    }
    return false;
  };
  struct Entry
  {
    int t, x, y;
  };
  std::vector<char> done(nt, 0);
  std::vector<Entry> stack;
  auto emit = [&](int t, int x, int y) {
    const auto& T = triangles[t];
    const int w = T[0] != x && T[0] != y ? T[0] : (T[1] != x && T[1] != y ? T[1] : T[2]);
    // Whether the strip, ending with (u, v) just before w, would list (u, v, w) as counter-
    // clockwise: as listed at an even index, swapped at an odd one.
    auto right = [&](int u, int v, std::size_t size) {
      const bool asListed = (size - 2) % 2 == 0;
      return counterClockwise(t, asListed ? u : v, asListed ? v : u, w);
    };
    const std::size_t n = s.size();
    if (n == 0)
    {
      s.push_back(x);
      s.push_back(y);
      if (!right(x, y, 2))
      {
        std::swap(s[0], s[1]);
      }
    }
    else if ((s[n - 2] == x && s[n - 1] == y) || (s[n - 2] == y && s[n - 1] == x))
    {
      const int u = s[n - 2], v = s[n - 1];
      if (!right(u, v, n))
      {
        s.insert(s.end(), { v, u }); // (u, v, v), (v, v, u): degenerate; order and parity swap
      }
    }
    else if (s[n - 1] == x || s[n - 1] == y)
    {
      // Ends with one of them, z: "z o" or "z z o" (degenerate) end the strip with (z, o) at
      // either parity.
      const int z = s[n - 1], o = z == x ? y : x;
      if (right(z, o, n + 2))
      {
        s.insert(s.end(), { z, o });
      }
      else
      {
        s.insert(s.end(), { z, z, o });
      }
    }
    else
    {
      // "q x x y" or "q y y x" (degenerate): ends with the edge in either order.
      const int q = s[n - 1];
      if (right(x, y, n + 4))
      {
        s.insert(s.end(), { q, x, x, y });
      }
      else
      {
        s.insert(s.end(), { q, y, y, x });
      }
    }
    s.push_back(w);
    done[t] = 1;
    const int m = s[s.size() - 2];
    const int other = m == x ? y : x;
    const int side = across(t, other, w), ahead = across(t, m, w);
    if (side >= 0 && !done[side])
    {
      stack.push_back({ side, other, w });
    }
    if (ahead >= 0 && !done[ahead])
    {
      stack.push_back({ ahead, m, w }); // popped next: continues without a jump
    }
  };
  for (std::size_t root = 0; root < nt; ++root)
  {
    if (done[root])
    {
      continue;
    }
    const int r = static_cast<int>(root);
    const auto& T = triangles[root];
    emit(r, T[0], T[1]);
    // The root's third edge (its first two vertices) is behind the strip's start.
    const int back = across(r, T[0], T[1]);
    if (back >= 0 && !done[back])
    {
      stack.insert(stack.begin(), { back, T[0], T[1] });
    }
    while (!stack.empty())
    {
      const Entry e = stack.back();
      stack.pop_back();
      if (!done[e.t])
      {
        emit(e.t, e.x, e.y);
      }
    }
  }
  return s;
}

} // namespace foam
