#pragma once

// Helpers shared by the TetMesh tests: the real CGAL meshes (Debian libcgal-demo) and InputError messages.

#include "ffInputErrorMessage.h"
#include "ffTestingHelpers.h"
