#pragma once
// Every header of the core that the Python module uses, in this one place (the other files include only this).

#include "spin/base/status.h"
#include "spin/io/obj_io.h"
#include "spin/io/rho_source.h"
#include "spin/io/tangent_file.h"
#include "spin/mesh/geometry.h"
#include "spin/mesh/mesh_problems.h"
#include "spin/mesh/mesh_repair.h"
#include "spin/mesh/primitives.h"
#include "spin/mesh/tri_mesh.h"
#include "spin/solver/boundary_edit.h"
#include "spin/solver/dirac_spectrum.h"
#include "spin/solver/ordering_cache.h"
#include "spin/solver/projection.h"
#include "spin/solver/rho_filters.h"
#include "spin/solver/spin_solver.h"
#include "spin/solver/willmore.h"
