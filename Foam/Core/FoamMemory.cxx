#include "FoamMemory.h"

#if defined(__GLIBC__)
#include <malloc.h>
#endif

namespace foam
{
void ReturnFreeMemory()
{
#if defined(__GLIBC__)
  malloc_trim(0);
#endif
}
} // namespace foam
