#pragma once
// Every header of the core that the Python module uses, in this one place (the other files include only this).

#include "spin/boundary_edit.h"
#include "spin/dirac_spectrum.h"
#include "spin/geometry.h"
#include "spin/mesh_problems.h"
#include "spin/mesh_repair.h"
#include "spin/obj_io.h"
#include "spin/ordering_cache.h"
#include "spin/primitives.h"
#include "spin/projection.h"
#include "spin/rho_filters.h"
#include "spin/rho_source.h"
#include "spin/spin_solver.h"
#include "spin/status.h"
#include "spin/tangent_file.h"
#include "spin/tri_mesh.h"
#include "spin/willmore.h"
