#include "FoamXMLCheck.h"

#include "FoamText.h"

#include <vtkCellArray.h>
#include <vtkDataArray.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include <expat.h>
#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace foam
{

namespace
{
using u64 = std::uint64_t;

/** The largest count or byte size a file of `size` bytes can stand for: zlib expands at most
 *  1032:1, an ascii value takes at least two characters. */
u64 Capacity(std::size_t size)
{
  return 1100 * static_cast<u64>(size) + 4096;
}

bool ParseCount(const char* s, u64& out)
{
  if (!s || !*s)
  {
    return false;
  }
  u64 v = 0;
  for (const char* p = s; *p; ++p)
  {
    if (*p < '0' || *p > '9' || v > (std::numeric_limits<u64>::max() - 9) / 10)
    {
      return false;
    }
    v = 10 * v + static_cast<u64>(*p - '0');
  }
  out = v;
  return true;
}

int TypeSize(const std::string& t)
{
  if (t == "Int8" || t == "UInt8")
  {
    return 1;
  }
  if (t == "Int16" || t == "UInt16")
  {
    return 2;
  }
  if (t == "Int32" || t == "UInt32" || t == "Float32")
  {
    return 4;
  }
  if (t == "Int64" || t == "UInt64" || t == "Float64")
  {
    return 8;
  }
  return 0;
}

const char* Attribute(const XML_Char** atts, const char* name)
{
  for (int i = 0; atts[i]; i += 2)
  {
    if (std::strcmp(atts[i], name) == 0)
    {
      return atts[i + 1];
    }
  }
  return nullptr;
}

/** One DataArray as declared. */
struct Array
{
  std::string where;  // e.g. "Piece 1 Polys <DataArray> 'offsets'"
  int piece = 0;      // 1-based; 0 outside a Piece
  std::string parent; // Points, PointData, CellData, Verts, ..., FieldData
  std::string name;
  std::string format;
  std::string type;
  int typeSize = 0;
  u64 components = 1;
  bool tuplesKnown = false;
  u64 tuples = 0; // expected (or declared) tuples when known
  bool stringsKnown = false; // a String array whose number of values is declared
  u64 strings = 0;           // its values (each one 0-terminated in the data)
  u64 offset = 0;
  std::string text; // ascii or inline base64 content
};

struct State
{
  std::size_t fileSize = 0;
  std::string error;
  std::vector<std::string> stack;
  bool headerLarge = false; // header_type UInt64
  bool littleEndian = true;
  bool compressed = false;
  int polyData = 0;
  int pieces = 0;
  u64 points = 0, cells = 0, lineCells[4] = { 0, 0, 0, 0 };
  bool inArray = false;        // inside an inline array (its text is collected)
  bool inAnyArray = false;     // inside any data array
  std::size_t anyArrayDepth = 0;
  std::size_t arrayDepth = 0; // the depth of the open inline DataArray
  std::vector<Array> arrays;
  std::set<std::string> names; // "piece/parent/name" of every named array, to find repeats
  bool appendedFound = false;
  std::string appendedEncoding;
  std::size_t appendedStart = 0; // byte index just after the AppendedData start tag
  XML_Parser parser = nullptr;

  void Fail(const std::string& why)
  {
    if (error.empty())
    {
      error = why;
    }
    XML_StopParser(parser, XML_FALSE);
  }
};

int Base64Value(char c)
{
  if (c >= 'A' && c <= 'Z')
  {
    return c - 'A';
  }
  if (c >= 'a' && c <= 'z')
  {
    return c - 'a' + 26;
  }
  if (c >= '0' && c <= '9')
  {
    return c - '0' + 52;
  }
  if (c == '+')
  {
    return 62;
  }
  if (c == '/')
  {
    return 63;
  }
  return -1;
}

/** Decodes base64 from text[pos...) in groups of four (each may be padded: VTK encodes a header
 *  and its data separately), skipping white space, until `want` bytes are out or the text ends
 *  (or a '<' or other character ends it). Returns the bytes decoded. */
std::string DecodeBase64(const char* text, std::size_t size, std::size_t pos, u64 want)
{
  std::string out;
  int group[4];
  int n = 0;
  for (std::size_t i = pos; i < size && out.size() < want; ++i)
  {
    const char c = text[i];
    if (c == ' ' || c == '\n' || c == '\r' || c == '\t')
    {
      continue;
    }
    if (c == '=')
    {
      group[n++] = -2;
    }
    else
    {
      const int v = Base64Value(c);
      if (v < 0)
      {
        break;
      }
      group[n++] = v;
    }
    if (n == 4)
    {
      n = 0;
      if (group[0] < 0 || group[1] < 0)
      {
        break;
      }
      out.push_back(static_cast<char>((group[0] << 2) | (group[1] >> 4)));
      if (group[2] >= 0)
      {
        out.push_back(static_cast<char>(((group[1] & 15) << 4) | (group[2] >> 2)));
        if (group[3] >= 0)
        {
          out.push_back(static_cast<char>(((group[2] & 3) << 6) | group[3]));
        }
      }
    }
  }
  return out;
}

/** A header word (UInt32 or UInt64, in the file's byte order) at bytes[at]. */
u64 Word(const unsigned char* bytes, bool large, bool little)
{
  const int n = large ? 8 : 4;
  u64 v = 0;
  for (int i = 0; i < n; ++i)
  {
    const u64 b = bytes[little ? i : n - 1 - i];
    v |= b << (8 * i);
  }
  return v;
}


/** The bytes of one binary array as the file holds them: its header words, then its data. */
struct Stream
{
  std::string owned;                   // decoded base64
  const unsigned char* bytes = nullptr; // owned.data() or a span of the file
  u64 size = 0;
};

/** Reads header word k of a stream (false past its end). */
bool HeaderWord(const State& s, const Stream& st, u64 k, u64& out)
{
  const u64 hs = s.headerLarge ? 8 : 4;
  if ((k + 1) * hs > st.size)
  {
    return false;
  }
  out = Word(st.bytes + k * hs, s.headerLarge, s.littleEndian);
  return true;
}

/** The decoded data of a checked binary array (uncompressed, or its zlib blocks inflated). */
bool Inflate(const State& s, const Stream& st, u64 headerWords, u64 bytes, std::string& out)
{
  const u64 hs = s.headerLarge ? 8 : 4;
  out.clear();
  if (!s.compressed)
  {
    out.assign(reinterpret_cast<const char*>(st.bytes + hs), bytes);
    return true;
  }
  u64 blocks = 0, blockSize = 0, lastSize = 0;
  HeaderWord(s, st, 0, blocks);
  HeaderWord(s, st, 1, blockSize);
  HeaderWord(s, st, 2, lastSize);
  u64 at = headerWords * hs;
  out.resize(bytes);
  u64 written = 0;
  for (u64 k = 0; k < blocks; ++k)
  {
    u64 c = 0;
    HeaderWord(s, st, 3 + k, c);
    const u64 want = (k + 1 == blocks && lastSize > 0) ? lastSize : blockSize;
    uLongf length = static_cast<uLongf>(want);
    if (at + c > st.size ||
      uncompress(reinterpret_cast<Bytef*>(&out[written]), &length, st.bytes + at,
        static_cast<uLong>(c)) != Z_OK ||
      length != want)
    {
      return false;
    }
    written += want;
    at += c;
  }
  return true;
}

/**
 * Checks one binary array and returns its number of values (-1 if refused): the uncompressed
 * size must be what the array declares (when known), a whole number of tuples, and the bytes it
 * needs must be in the file.
 */
long long CheckBinary(State& s, const Array& a, const Stream& st, u64* headerWords)
{
  const u64 hs = s.headerLarge ? 8 : 4;
  const u64 value = static_cast<u64>(a.typeSize) * a.components;
  const u64 available = st.size;
  u64 bytes = 0;
  if (!s.compressed)
  {
    u64 n = 0;
    if (!HeaderWord(s, st, 0, n))
    {
      s.Fail(Cat(a.where, ": its binary header is cut off"));
      return -1;
    }
    if (n > available - hs)
    {
      s.Fail(Cat(a.where, ": its header declares ", n, " bytes, the file holds fewer"));
      return -1;
    }
    bytes = n;
    *headerWords = 1;
  }
  else
  {
    u64 blocks = 0, blockSize = 0, lastSize = 0;
    if (!HeaderWord(s, st, 0, blocks) || !HeaderWord(s, st, 1, blockSize) ||
      !HeaderWord(s, st, 2, lastSize))
    {
      s.Fail(Cat(a.where, ": its compression header is cut off"));
      return -1;
    }
    if (blocks > available / hs)
    {
      s.Fail(Cat(a.where, ": its compression header declares ", blocks,
        " blocks, more than the file holds"));
      return -1;
    }
    if (lastSize > blockSize || (blocks > 0 && blockSize == 0))
    {
      s.Fail(Cat(a.where, ": its compression header has block sizes ", blockSize, " and ",
        lastSize));
      return -1;
    }
    if (blocks > 0 && (blockSize > Capacity(s.fileSize) ||
                        blocks - 1 > Capacity(s.fileSize) / blockSize))
    {
      s.Fail(Cat(a.where, ": ", blocks, " blocks of ", blockSize,
        " bytes cannot come from this file"));
      return -1;
    }
    u64 compressedTotal = 0;
    for (u64 k = 0; k < blocks; ++k)
    {
      u64 c = 0;
      if (!HeaderWord(s, st, 3 + k, c))
      {
        s.Fail(Cat(a.where, ": its compression header is cut off"));
        return -1;
      }
      if (c > available)
      {
        s.Fail(Cat(a.where, ": a compressed block of ", c, " bytes, the file holds fewer"));
        return -1;
      }
      compressedTotal += c;
    }
    if (compressedTotal > available - (3 + blocks) * hs)
    {
      s.Fail(Cat(a.where, ": its compressed blocks need ", compressedTotal,
        " bytes, the file holds fewer"));
      return -1;
    }
    bytes = blocks == 0 ? 0 : (blocks - 1) * blockSize + (lastSize > 0 ? lastSize : blockSize);
    *headerWords = 3 + blocks;
  }
  if (bytes % value != 0)
  {
    s.Fail(Cat(a.where, ": ", bytes, " bytes are not a whole number of ", value, "-byte tuples"));
    return -1;
  }
  if (a.tuplesKnown && bytes / value != a.tuples)
  {
    s.Fail(Cat(a.where, ": holds ", bytes / value, " tuples, ", a.tuples, " expected"));
    return -1;
  }
  return static_cast<long long>(bytes / static_cast<u64>(a.typeSize));
}

/** The integer value of type `type` at bytes (file byte order). */
long long IntegerAt(const State& s, const std::string& type, const unsigned char* bytes)
{
  const int n = TypeSize(type);
  u64 v = 0;
  for (int i = 0; i < n; ++i)
  {
    v |= static_cast<u64>(bytes[s.littleEndian ? i : n - 1 - i]) << (8 * i);
  }
  if (type[0] == 'I' && n < 8 && (v >> (8 * n - 1)) != 0)
  {
    v |= ~u64(0) << (8 * n); // sign extension
  }
  if (type == "Float32" || type == "Float64")
  {
    double d = 0.0;
    if (n == 4)
    {
      float f = 0.0f;
      const std::uint32_t w = static_cast<std::uint32_t>(v);
      std::memcpy(&f, &w, 4);
      d = f;
    }
    else
    {
      std::memcpy(&d, &v, 8);
    }
    return std::isfinite(d) && std::fabs(d) < 9e18 ? static_cast<long long>(d) : -1;
  }
  return static_cast<long long>(v);
}

/**
 * Checks an array's data and returns its number of values (-1 if refused); for offsets arrays
 * also its last value (the connectivity size VTK will allocate).
 */
long long CheckArray(State& s, const Array& a, const char* file, std::size_t dataBegin,
  long long* lastValue)
{
  *lastValue = 0;
  const bool wantLast = a.name == "offsets";
  if (a.format == "ascii")
  {
    u64 words = 0;
    bool inWord = false;
    std::size_t lastStart = 0, lastEnd = 0;
    for (std::size_t i = 0; i < a.text.size(); ++i)
    {
      const char c = a.text[i];
      const bool space = c == ' ' || c == '\n' || c == '\r' || c == '\t';
      if (!space && !inWord)
      {
        ++words;
        lastStart = i;
      }
      if (!space)
      {
        lastEnd = i + 1;
      }
      inWord = !space;
    }
    if (words % a.components != 0)
    {
      s.Fail(Cat(a.where, ": ", words, " ascii values are not whole tuples of ", a.components));
      return -1;
    }
    if (a.tuplesKnown && words / a.components != a.tuples)
    {
      s.Fail(Cat(a.where, ": holds ", words / a.components, " ascii tuples, ", a.tuples,
        " expected"));
      return -1;
    }
    if (a.stringsKnown)
    {
      // Ascii strings are their byte values, each value ended by a 0.
      std::istringstream in(a.text);
      u64 zeros = 0;
      std::string w, last;
      while (in >> w)
      {
        zeros += w == "0";
        last = w;
      }
      if (zeros != a.strings || (words > 0 && last != "0"))
      {
        s.Fail(Cat(a.where, ": holds ", zeros, " 0-terminated strings, ", a.strings, " declared"));
        return -1;
      }
    }
    if (wantLast && words > 0)
    {
      const std::string w = a.text.substr(lastStart, lastEnd - lastStart);
      u64 v = 0;
      *lastValue = ParseCount(w.c_str(), v) && v < (u64(1) << 62) ? static_cast<long long>(v) : -1;
    }
    return static_cast<long long>(words);
  }
  Stream st;
  const u64 hs = s.headerLarge ? 8 : 4;
  if (a.format == "binary")
  {
    st.owned = DecodeBase64(a.text.data(), a.text.size(), 0, std::numeric_limits<u64>::max());
  }
  else if (s.appendedEncoding == "raw")
  {
    st.bytes = reinterpret_cast<const unsigned char*>(file + dataBegin + a.offset);
    st.size = s.fileSize - (dataBegin + a.offset);
  }
  else
  {
    // Appended base64: the header is encoded on its own, the data after it.
    const std::size_t at = dataBegin + static_cast<std::size_t>(a.offset);
    const u64 headerWords = s.compressed ? 3 : 1;
    st.owned = DecodeBase64(file, s.fileSize, at, headerWords * hs);
    u64 more = 0;
    if (st.owned.size() >= hs)
    {
      const u64 w =
        Word(reinterpret_cast<const unsigned char*>(st.owned.data()), s.headerLarge, s.littleEndian);
      more = s.compressed ? (w <= s.fileSize / hs ? (3 + w) * hs : 0) : hs + w;
    }
    if (more > 0)
    {
      st.owned = DecodeBase64(file, s.fileSize, at, std::min<u64>(more, s.fileSize));
      if (s.compressed)
      {
        // and the compressed blocks
        u64 total = (3 + Word(reinterpret_cast<const unsigned char*>(st.owned.data()),
                           s.headerLarge, s.littleEndian)) * hs;
        const u64 blocks = total / hs - 3;
        for (u64 k = 0; k < blocks && (4 + k) * hs <= st.owned.size(); ++k)
        {
          total += Word(reinterpret_cast<const unsigned char*>(st.owned.data()) + (3 + k) * hs,
            s.headerLarge, s.littleEndian);
        }
        st.owned = DecodeBase64(file, s.fileSize, at, std::min<u64>(total, s.fileSize));
      }
    }
  }
  if (st.bytes == nullptr)
  {
    st.bytes = reinterpret_cast<const unsigned char*>(st.owned.data());
    st.size = st.owned.size();
  }
  u64 headerWords = 0;
  const long long values = CheckBinary(s, a, st, &headerWords);
  if (values < 0)
  {
    return -1;
  }
  if (a.stringsKnown)
  {
    std::string data;
    if (!Inflate(s, st, headerWords, static_cast<u64>(values), data))
    {
      s.Fail(Cat(a.where, ": its compressed data do not inflate to their declared size"));
      return -1;
    }
    const u64 zeros = static_cast<u64>(std::count(data.begin(), data.end(), '\0'));
    if (zeros != a.strings || (!data.empty() && data.back() != '\0'))
    {
      s.Fail(Cat(a.where, ": holds ", zeros, " 0-terminated strings, ", a.strings, " declared"));
      return -1;
    }
  }
  if (wantLast && values > 0)
  {
    const u64 bytes = static_cast<u64>(values) * static_cast<u64>(a.typeSize);
    std::string data;
    if (!Inflate(s, st, headerWords, bytes, data))
    {
      s.Fail(Cat(a.where, ": its compressed data do not inflate to their declared size"));
      return -1;
    }
    *lastValue = IntegerAt(
      s, a.type, reinterpret_cast<const unsigned char*>(data.data()) + bytes - a.typeSize);
  }
  return values;
}

void XMLCALL Start(void* user, const XML_Char* name, const XML_Char** atts)
{
  State& s = *static_cast<State*>(user);
  if (!s.error.empty())
  {
    return;
  }
  const std::string element = name;
  const std::string parent = s.stack.empty() ? "" : s.stack.back();
  s.stack.push_back(element);
  if (s.stack.size() == 1)
  {
    if (element != "VTKFile")
    {
      s.Fail(Cat("the root element is <", element, ">, not <VTKFile>"));
      return;
    }
    const char* type = Attribute(atts, "type");
    if (!type)
    {
      s.Fail("<VTKFile> has no type attribute");
      return;
    }
    if (std::strcmp(type, "PolyData") != 0)
    {
      s.Fail(Cat("<VTKFile> is of type '", type, "', not PolyData"));
      return;
    }
    const char* order = Attribute(atts, "byte_order");
    if (order && std::strcmp(order, "LittleEndian") != 0 && std::strcmp(order, "BigEndian") != 0)
    {
      s.Fail(Cat("<VTKFile> has byte_order '", order, "'"));
      return;
    }
    s.littleEndian = !order || std::strcmp(order, "LittleEndian") == 0;
    const char* header = Attribute(atts, "header_type");
    if (header && std::strcmp(header, "UInt32") != 0 && std::strcmp(header, "UInt64") != 0)
    {
      s.Fail(Cat("<VTKFile> has header_type '", header, "' (UInt32 or UInt64)"));
      return;
    }
    s.headerLarge = header && std::strcmp(header, "UInt64") == 0;
    const char* compressor = Attribute(atts, "compressor");
    if (compressor && *compressor && std::strcmp(compressor, "vtkZLibDataCompressor") != 0)
    {
      s.Fail(Cat("<VTKFile> has compressor '", compressor,
        "' (this reader takes zlib-compressed or uncompressed files)"));
      return;
    }
    s.compressed = compressor && *compressor;
    return;
  }
  if (element == "PolyData")
  {
    if (parent != "VTKFile" || ++s.polyData > 1)
    {
      s.Fail("<PolyData> must appear once, inside <VTKFile>");
    }
    return;
  }
  if (element == "Piece")
  {
    if (parent != "PolyData")
    {
      s.Fail("<Piece> outside <PolyData>");
      return;
    }
    ++s.pieces;
    const char* names[5] = { "NumberOfPoints", "NumberOfVerts", "NumberOfLines",
      "NumberOfStrips", "NumberOfPolys" };
    u64 values[5] = { 0, 0, 0, 0, 0 };
    for (int k = 0; k < 5; ++k)
    {
      const char* v = Attribute(atts, names[k]);
      if (v && (!ParseCount(v, values[k]) || values[k] > Capacity(s.fileSize) ||
                 values[k] > static_cast<u64>(std::numeric_limits<int>::max())))
      {
        s.Fail(Cat("<Piece> ", s.pieces, ": ", names[k], "=\"", v,
          "\" is not a count this file can hold"));
        return;
      }
    }
    s.points = values[0];
    s.cells = values[1] + values[2] + values[3] + values[4];
    for (int k = 0; k < 4; ++k)
    {
      s.lineCells[k] = values[k + 1];
    }
    return;
  }
  if (element == "AppendedData")
  {
    if (parent != "VTKFile" || s.appendedFound)
    {
      s.Fail("<AppendedData> must appear at most once, inside <VTKFile>");
      return;
    }
    const char* encoding = Attribute(atts, "encoding");
    s.appendedEncoding = encoding ? encoding : "";
    if (s.appendedEncoding != "raw" && s.appendedEncoding != "base64")
    {
      s.Fail(Cat("<AppendedData> has encoding '", s.appendedEncoding, "' (raw or base64)"));
      return;
    }
    s.appendedFound = true;
    s.appendedStart = static_cast<std::size_t>(XML_GetCurrentByteIndex(s.parser)) +
      static_cast<std::size_t>(XML_GetCurrentByteCount(s.parser));
    XML_StopParser(s.parser, XML_FALSE); // what follows is data, not XML
    return;
  }
  // VTK takes every element inside these as an array (and dereferences its type), and every
  // element inside an array as an information key.
  const bool arrayContainer = parent == "FieldData" || parent == "PointData" ||
    parent == "CellData" || parent == "Points" || parent == "Verts" || parent == "Lines" ||
    parent == "Strips" || parent == "Polys";
  if (s.inAnyArray)
  {
    const bool key = element == "InformationKey" && parent != "InformationKey";
    if (!(key || (element == "Value" && parent == "InformationKey")))
    {
      s.Fail(Cat("<", element, "> inside <", parent, ">: a data array holds only its values and "
        "<InformationKey> elements"));
      return;
    }
    if (key && (!Attribute(atts, "name") || !Attribute(atts, "location")))
    {
      s.Fail("<InformationKey> without name or location");
    }
    return;
  }
  if (element != "DataArray" && element != "Array")
  {
    if (arrayContainer)
    {
      s.Fail(Cat("<", element, "> inside <", parent, ">: only data arrays belong there"));
    }
    return;
  }
  Array a;
  const char* arrayName = Attribute(atts, "Name");
  a.name = arrayName ? arrayName : "";
  a.parent = parent;
  a.piece = (parent == "FieldData") ? 0 : s.pieces;
  a.where = Cat(a.piece > 0 ? Cat("Piece ", a.piece, " ") : std::string(), parent, " <",
    element, ">", arrayName ? Cat(" '", arrayName, "'") : std::string());
  if (arrayName)
  {
    // VTK finds an array's output by its name: two of one name in one place mix their types.
    const std::string key = Cat(a.piece, "/", parent, "/", arrayName);
    if (!s.names.insert(key).second)
    {
      s.Fail(Cat(a.where, ": a second array of that name in <", parent, ">"));
      return;
    }
  }
  const char* type = Attribute(atts, "type");
  if (!type)
  {
    s.Fail(Cat(a.where, ": no type attribute"));
    return;
  }
  a.type = type;
  // Strings (vtkStringArray: the bytes of the values, each ended by a 0) are checked as bytes.
  const bool isString = a.type == "String";
  a.typeSize = isString ? 1 : TypeSize(type);
  if (isString && parent != "FieldData" && parent != "PointData" && parent != "CellData")
  {
    s.Fail(Cat(a.where, ": a string array inside <", parent, ">"));
    return;
  }
  if (a.typeSize == 0)
  {
    s.Fail(Cat(a.where, ": type '", type, "' is not a numeric type this reader takes"));
    return;
  }
  if (const char* c = Attribute(atts, "NumberOfComponents"))
  {
    if (!ParseCount(c, a.components) || a.components < 1 || a.components > 4096)
    {
      s.Fail(Cat(a.where, ": NumberOfComponents=\"", c, "\" (1 to 4096)"));
      return;
    }
  }
  if (const char* t = Attribute(atts, "NumberOfTuples"))
  {
    if (!ParseCount(t, a.tuples) || a.tuples > Capacity(s.fileSize) ||
      a.tuples * a.components > Capacity(s.fileSize))
    {
      s.Fail(Cat(a.where, ": NumberOfTuples=\"", t, "\" is not a count this file can hold"));
      return;
    }
    a.tuplesKnown = true;
  }
  // What the Piece says the array must hold.
  if (parent == "Points" || parent == "PointData" || parent == "CellData")
  {
    if (s.pieces == 0)
    {
      s.Fail(Cat(a.where, ": outside a <Piece>"));
      return;
    }
    if (parent == "Points" && a.components != 3)
    {
      s.Fail(Cat(a.where, ": points have 3 components, not ", a.components));
      return;
    }
    const u64 expected = parent == "CellData" ? s.cells : s.points;
    if (a.tuplesKnown && a.tuples != expected)
    {
      s.Fail(Cat(a.where, ": NumberOfTuples=\"", a.tuples, "\", the piece has ", expected));
      return;
    }
    a.tuplesKnown = true;
    a.tuples = expected;
  }
  else if (parent == "Verts" || parent == "Lines" || parent == "Strips" || parent == "Polys")
  {
    const int k = parent == "Verts" ? 0 : parent == "Lines" ? 1 : parent == "Strips" ? 2 : 3;
    if (s.pieces == 0)
    {
      s.Fail(Cat(a.where, ": outside a <Piece>"));
      return;
    }
    if (a.components != 1)
    {
      s.Fail(Cat(a.where, ": cell arrays have one component"));
      return;
    }
    if (a.type[0] == 'F')
    {
      s.Fail(Cat(a.where, ": cell arrays hold integers, not ", a.type));
      return;
    }
    if (a.name == "offsets")
    {
      a.tuplesKnown = true;
      a.tuples = s.lineCells[k];
    }
    else if (a.name != "connectivity")
    {
      s.Fail(Cat(a.where, ": a cell array is 'connectivity' or 'offsets'"));
      return;
    }
  }
  else if (parent != "FieldData")
  {
    s.Fail(Cat(a.where, ": a data array inside <", parent, ">"));
    return;
  }
  if (isString)
  {
    // VTK reads as many 0-terminated values as declared, past the data if they are fewer.
    a.stringsKnown = a.tuplesKnown;
    a.strings = a.tuples * a.components;
    a.tuplesKnown = false; // its bytes do not tell its values
    a.components = 1;
  }
  // As VTK decides: an offset makes an array appended, whatever its format says.
  const char* format = Attribute(atts, "format");
  const char* offset = Attribute(atts, "offset");
  a.format = format ? format : "ascii";
  if (offset && a.format != "appended")
  {
    s.Fail(Cat(a.where, ": an offset, but format '", format ? format : "", "' (not 'appended')"));
    return;
  }
  if (a.format == "appended")
  {
    if (!offset || !ParseCount(offset, a.offset) || a.offset > s.fileSize)
    {
      s.Fail(Cat(a.where, ": appended without a valid offset"));
      return;
    }
    s.arrays.push_back(a);
    s.inAnyArray = true;
    s.anyArrayDepth = s.stack.size();
    return;
  }
  if (a.format != "ascii" && a.format != "binary")
  {
    s.Fail(Cat(a.where, ": format '", a.format, "' (ascii, binary or appended)"));
    return;
  }
  s.inArray = true;
  s.arrayDepth = s.stack.size();
  s.inAnyArray = true;
  s.anyArrayDepth = s.stack.size();
  s.arrays.push_back(a);
}

void XMLCALL End(void* user, const XML_Char* /*name*/)
{
  State& s = *static_cast<State*>(user);
  const std::size_t depth = s.stack.size();
  if (!s.stack.empty())
  {
    s.stack.pop_back();
  }
  if (s.inArray && depth == s.arrayDepth)
  {
    s.inArray = false;
  }
  if (s.inAnyArray && depth == s.anyArrayDepth)
  {
    s.inAnyArray = false;
  }
}

void XMLCALL Text(void* user, const XML_Char* text, int length)
{
  State& s = *static_cast<State*>(user);
  if (s.inArray && s.stack.size() == s.arrayDepth && !s.arrays.empty())
  {
    s.arrays.back().text.append(text, static_cast<std::size_t>(length));
  }
}

} // namespace

bool CheckPolyDataXML(const char* data, std::size_t size, std::string* error)
{
  State s;
  s.fileSize = size;
  XML_Parser parser = XML_ParserCreate(nullptr);
  if (!parser)
  {
    if (error)
    {
      *error = "out of memory";
    }
    return false;
  }
  s.parser = parser;
  XML_SetUserData(parser, &s);
  XML_SetElementHandler(parser, Start, End);
  XML_SetCharacterDataHandler(parser, Text);
  // Parse in chunks (expat takes an int length); the appended data stop the parser.
  std::size_t done = 0;
  bool finished = false;
  while (!finished)
  {
    const std::size_t chunk = std::min<std::size_t>(size - done, 1 << 24);
    const bool last = done + chunk == size;
    const XML_Status status = XML_Parse(parser, data + done, static_cast<int>(chunk), last);
    done += chunk;
    if (status != XML_STATUS_OK)
    {
      if (s.error.empty() && !s.appendedFound)
      {
        s.error = Cat("not well-formed XML at line ", XML_GetCurrentLineNumber(parser), ": ",
          XML_ErrorString(XML_GetErrorCode(parser)));
      }
      finished = true;
    }
    finished = finished || last;
  }
  XML_ParserFree(parser);
  if (s.error.empty() && s.polyData != 1)
  {
    s.error = "no <PolyData> element";
  }
  // Where the appended data begin: after white space and a '_'.
  std::size_t begin = 0;
  bool anyAppended = false;
  for (const Array& a : s.arrays)
  {
    anyAppended = anyAppended || a.format == "appended";
  }
  if (s.error.empty() && anyAppended)
  {
    if (!s.appendedFound)
    {
      s.error = "appended arrays, but the file has no <AppendedData>";
    }
    else
    {
      std::size_t p = s.appendedStart;
      while (p < size && (data[p] == ' ' || data[p] == '\n' || data[p] == '\r' || data[p] == '\t'))
      {
        ++p;
      }
      if (p >= size || data[p] != '_')
      {
        s.error = "<AppendedData> does not begin with '_'";
      }
      begin = p + 1;
    }
  }
  // Every array's data; then each cell array's last offset against its connectivity.
  struct CellArrays
  {
    int piece;
    std::string parent;
    long long lastOffset = -2; // -2: no offsets array
    long long connectivity = -2;
  };
  std::vector<CellArrays> cellArrays;
  for (const Array& a : s.arrays)
  {
    if (!s.error.empty())
    {
      break;
    }
    if (a.format == "appended" && a.offset > size - std::min(size, begin))
    {
      s.error = Cat(a.where, ": offset ", a.offset, " is past the appended data");
      break;
    }
    long long last = 0;
    const long long values = CheckArray(s, a, data, begin, &last);
    if (values < 0)
    {
      break;
    }
    if (a.name == "offsets" || a.name == "connectivity")
    {
      CellArrays* c = nullptr;
      for (CellArrays& x : cellArrays)
      {
        if (x.piece == a.piece && x.parent == a.parent)
        {
          c = &x;
        }
      }
      if (!c)
      {
        cellArrays.push_back({ a.piece, a.parent });
        c = &cellArrays.back();
      }
      (a.name == "offsets" ? c->lastOffset : c->connectivity) =
        a.name == "offsets" ? (values > 0 ? last : 0) : values;
    }
  }
  for (const CellArrays& c : cellArrays)
  {
    if (!s.error.empty())
    {
      break;
    }
    const std::string where = Cat("Piece ", c.piece, " ", c.parent);
    if (c.lastOffset == -2 || c.connectivity == -2)
    {
      s.error = Cat(where, ": needs both 'connectivity' and 'offsets'");
    }
    else if (c.lastOffset != c.connectivity)
    {
      s.error = Cat(where, ": the last offset is ", c.lastOffset, ", the connectivity has ",
        c.connectivity, " ids");
    }
  }
  if (!s.error.empty())
  {
    return Fail(error, s.error);
  }
  return true;
}

bool CheckPolyDataCells(vtkPolyData* data, std::string* error)
{
  auto fail = [&](const std::string& why) {
    if (error)
    {
      *error = why;
    }
    return false;
  };
  const vtkIdType points = data->GetNumberOfPoints();
  if (vtkPoints* p = data->GetPoints())
  {
    for (vtkIdType i = 0; i < points; ++i)
    {
      double x[3];
      p->GetPoint(i, x);
      if (!std::isfinite(x[0]) || !std::isfinite(x[1]) || !std::isfinite(x[2]))
      {
        return fail(Cat("point ", i, " has a coordinate that is not finite"));
      }
    }
  }
  vtkCellArray* arrays[4] = { data->GetVerts(), data->GetLines(), data->GetStrips(),
    data->GetPolys() };
  const char* names[4] = { "Verts", "Lines", "Strips", "Polys" };
  for (int k = 0; k < 4; ++k)
  {
    vtkCellArray* ca = arrays[k];
    if (!ca)
    {
      continue;
    }
    vtkDataArray* offsets = ca->GetOffsetsArray();
    vtkDataArray* connectivity = ca->GetConnectivityArray();
    if (!offsets || !connectivity)
    {
      continue;
    }
    const vtkIdType n = offsets->GetNumberOfTuples();
    const vtkIdType size = connectivity->GetNumberOfTuples();
    if (n == 0)
    {
      continue;
    }
    if (offsets->GetComponent(0, 0) != 0)
    {
      return fail(Cat(names[k], ": the first offset is not 0"));
    }
    for (vtkIdType i = 1; i < n; ++i)
    {
      if (offsets->GetComponent(i, 0) < offsets->GetComponent(i - 1, 0))
      {
        return fail(Cat(names[k], ": offsets decrease at cell ", i - 1));
      }
    }
    if (offsets->GetComponent(n - 1, 0) != static_cast<double>(size))
    {
      return fail(Cat(names[k], ": the offsets end at ", offsets->GetComponent(n - 1, 0),
        ", the connectivity has ", size, " ids"));
    }
    for (vtkIdType i = 0; i < size; ++i)
    {
      const double id = connectivity->GetComponent(i, 0);
      if (!(id >= 0 && id < static_cast<double>(points)))
      {
        return fail(Cat(names[k], ": point id ", id, " is not one of the ", points, " points"));
      }
    }
  }
  return true;
}

} // namespace foam
