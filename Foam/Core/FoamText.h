/**
 * @file FoamText.h
 * @brief Small helpers to build one-line messages and report them.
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

/** Sets *error (if given) to the message and returns false: `return Fail(error, "...");`. */
inline bool Fail(std::string* error, const std::string& message)
{
  if (error)
  {
    *error = message;
  }
  return false;
}
} // namespace foam

#endif
