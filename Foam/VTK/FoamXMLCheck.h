/**
 * @file FoamXMLCheck.h
 * @brief Checks a VTK XML PolyData file before VTK parses it, and the cells VTK read after.
 *
 * VTK 9.1's XML reader trusts what a file declares: a negative NumberOfTuples or NumberOfStrips
 * overflows its buffers, a missing type attribute dereferences a null pointer, a huge
 * NumberOfComponents makes it allocate for ever. CheckPolyDataXML parses the XML structure with
 * expat (stopping where the appended data begins, as VTK does), and checks every count and size
 * the file declares against the data it holds: the element structure, the DataArray types,
 * component and tuple counts against the Piece's counts, ascii value counts, and the binary
 * headers (uncompressed sizes and compressed block tables, inline base64 or appended raw/base64)
 * against the bytes present. CheckPolyDataCells then checks what VTK built: offsets increasing
 * from 0 to the connectivity's size, point ids within the points, finite coordinates.
 * Every refusal is one line naming the element and the rule.
 */
#ifndef FoamXMLCheck_h
#define FoamXMLCheck_h

#include <cstddef>
#include <string>

class vtkPolyData;

namespace foam
{

/** True if the bytes of a .vtp file are safe for vtkXMLPolyDataReader; else a one-line reason. */
bool CheckPolyDataXML(const char* data, std::size_t size, std::string* error);

/** True if the cell arrays and points of poly data are consistent; else a one-line reason. */
bool CheckPolyDataCells(vtkPolyData* data, std::string* error);

} // namespace foam

#endif
