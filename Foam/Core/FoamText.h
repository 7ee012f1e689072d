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

/** The message on one line: control characters (a newline in a file name or in a value read
 *  from a file) become spaces. */
inline std::string OneLine(std::string message)
{
  for (char& c : message)
  {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f)
    {
      c = ' ';
    }
  }
  return message;
}

/** Sets *error (if given) to the message (on one line) and returns false:
 *  `return Fail(error, "...");`. */
inline bool Fail(std::string* error, const std::string& message)
{
  if (error)
  {
    *error = OneLine(message);
  }
  return false;
}
} // namespace foam

#endif
