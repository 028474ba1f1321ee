#include "demix/parallel/decomposition.hpp"

#include <zoltan.h>

#include <algorithm>
#include <cfloat>
#include <stdexcept>
#include <string>

namespace demix::parallel {

namespace {

// Zoltan's query functions: the points of the process, as objects with one
// id entry (their index), their weight if any and three coordinates.
struct Points {
  const std::vector<Vec3>& x;
  const std::vector<float>* weights;
};

int count_points(void* data, int* err) {
  *err = ZOLTAN_OK;
  return int(static_cast<const Points*>(data)->x.size());
}

void list_points(void* data, int, int, ZOLTAN_ID_PTR gids, ZOLTAN_ID_PTR lids, int weight_dim,
                 float* weights, int* err) {
  const Points& pts = *static_cast<const Points*>(data);
  for (std::size_t i = 0; i < pts.x.size(); ++i)
    gids[i] = lids[i] = ZOLTAN_ID_TYPE(i);
  if (weight_dim == 1) std::copy(pts.weights->begin(), pts.weights->end(), weights);
  *err = ZOLTAN_OK;
}

int dimensions(void*, int* err) {
  *err = ZOLTAN_OK;
  return 3;
}

void coordinates(void* data, int, int, int n, ZOLTAN_ID_PTR, ZOLTAN_ID_PTR lids, int, double* xyz,
                 int* err) {
  const std::vector<Vec3>& pts = static_cast<const Points*>(data)->x;
  for (int k = 0; k < n; ++k) {
    const Vec3& p = pts[lids[k]];
    xyz[3 * k] = p.x, xyz[3 * k + 1] = p.y, xyz[3 * k + 2] = p.z;
  }
  *err = ZOLTAN_OK;
}

void check(int rc, const char* what) {
  if (rc != ZOLTAN_OK && rc != ZOLTAN_WARN)
    throw std::runtime_error(std::string("Zoltan: ") + what + " failed");
}

}  // namespace

Decomposition::Decomposition(MPI_Comm comm, int parts) : parts_(parts) {
  static const bool initialised = [] {
    float version = 0;
    check(Zoltan_Initialize(0, nullptr, &version), "initialisation");
    return true;
  }();
  (void)initialised;
  zz_ = Zoltan_Create(comm);
  if (!zz_) throw std::runtime_error("Zoltan: cannot create a partitioner");
  Zoltan_Set_Param(zz_, "DEBUG_LEVEL", "0");
  Zoltan_Set_Param(zz_, "LB_METHOD", "RCB");
  Zoltan_Set_Param(zz_, "LB_APPROACH", "PARTITION");
  Zoltan_Set_Param(zz_, "NUM_GID_ENTRIES", "1");
  Zoltan_Set_Param(zz_, "NUM_LID_ENTRIES", "1");
  Zoltan_Set_Param(zz_, "OBJ_WEIGHT_DIM", "0");
  Zoltan_Set_Param(zz_, "RETURN_LISTS", "NONE");
  Zoltan_Set_Param(zz_, "KEEP_CUTS", "1");
  // RCB stops its search for each cut within this imbalance (Zoltan's
  // default 1.1 would leave up to 10 %): under the 3 % that calls new cuts.
  Zoltan_Set_Param(zz_, "IMBALANCE_TOL", "1.01");
  Zoltan_Set_Param(zz_, "RCB_OUTPUT_LEVEL", "0");
  Zoltan_Set_Param(zz_, "NUM_GLOBAL_PARTS", std::to_string(parts).c_str());
  procs_.resize(std::size_t(parts) + 1);
  found_.resize(std::size_t(parts) + 1);
}

Decomposition::~Decomposition() {
  Zoltan_Destroy(&zz_);
}

void Decomposition::balance(const std::vector<Vec3>& points, const std::vector<float>* weights) {
  if (weights && weights->size() != points.size())
    throw std::invalid_argument("Decomposition::balance: one weight per point");
  Zoltan_Set_Param(zz_, "OBJ_WEIGHT_DIM", weights ? "1" : "0");
  Points pts{points, weights};
  void* data = &pts;
  Zoltan_Set_Num_Obj_Fn(zz_, count_points, data);
  Zoltan_Set_Obj_List_Fn(zz_, list_points, data);
  Zoltan_Set_Num_Geom_Fn(zz_, dimensions, data);
  Zoltan_Set_Geom_Multi_Fn(zz_, coordinates, data);
  int changes = 0, gid_entries = 0, lid_entries = 0, imports = 0, exports = 0;
  ZOLTAN_ID_PTR import_gids = nullptr, import_lids = nullptr, export_gids = nullptr,
                export_lids = nullptr;
  int *import_procs = nullptr, *import_parts = nullptr, *export_procs = nullptr,
      *export_parts = nullptr;
  check(Zoltan_LB_Partition(zz_, &changes, &gid_entries, &lid_entries, &imports, &import_gids,
                            &import_lids, &import_procs, &import_parts, &exports, &export_gids,
                            &export_lids, &export_procs, &export_parts),
        "RCB partitioning");
  Zoltan_LB_Free_Part(&import_gids, &import_lids, &import_procs, &import_parts);
  Zoltan_LB_Free_Part(&export_gids, &export_lids, &export_procs, &export_parts);
}

int Decomposition::owner(const Vec3& x) const {
  double c[3] = {x.x, x.y, x.z};
  int proc = 0, part = 0;
  check(Zoltan_LB_Point_PP_Assign(zz_, c, &proc, &part), "point assignment");
  return part;
}

void Decomposition::near(const Vec3& x, double reach, std::vector<int>& out) const {
  int nprocs = 0, nparts = 0;
  check(
      Zoltan_LB_Box_PP_Assign(zz_, x.x - reach, x.y - reach, x.z - reach, x.x + reach, x.y + reach,
                              x.z + reach, procs_.data(), &nprocs, found_.data(), &nparts),
      "box assignment");
  out.assign(found_.begin(), found_.begin() + nparts);
}

void Decomposition::box(int part, Vec3& lo, Vec3& hi) const {
  if (parts_ == 1) {  // no cut: Zoltan gives an empty box
    lo = {-DBL_MAX, -DBL_MAX, -DBL_MAX};
    hi = {DBL_MAX, DBL_MAX, DBL_MAX};
    return;
  }
  int ndim = 0;
  check(Zoltan_RCB_Box(zz_, part, &ndim, &lo.x, &lo.y, &lo.z, &hi.x, &hi.y, &hi.z), "RCB box");
}

}  // namespace demix::parallel
