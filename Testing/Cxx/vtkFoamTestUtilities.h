/** Helpers of the tests of the vtkFoam* algorithms. */
#ifndef vtkFoamTestUtilities_h
#define vtkFoamTestUtilities_h

#include <vtkCommand.h>

#include <string>

namespace foamtest
{
/** Counts the ErrorEvents of the objects it observes and keeps the last message. */
class ErrorCounter : public vtkCommand
{
public:
  static ErrorCounter* New() { return new ErrorCounter; }
  void Execute(vtkObject*, unsigned long, void* data) override
  {
    ++this->Count;
    this->Last = data ? static_cast<const char*>(data) : "";
  }
  int Count = 0;
  std::string Last;
};
} // namespace foamtest

#endif
