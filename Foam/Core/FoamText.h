/**
 * @file FoamText.h
 * @brief Small helper to build one-line messages.
 */
#ifndef FoamText_h
#define FoamText_h

#include <sstream>
#include <string>

namespace foam
{
/** Concatenates its arguments as an ostream would print them (17 significant digits). */
template <typename... T>
std::string Cat(const T&... parts)
{
  std::ostringstream s;
  s.precision(17);
  (s << ... << parts);
  return s.str();
}
} // namespace foam

#endif
