#include "gis/gdal_support.h"

#include <cpl_conv.h>
#include <cpl_string.h>
#include <cpl_vsi.h>
#include <gdal_priv.h>

#include <atomic>
#include <mutex>

namespace bionic::gis {

void RegisterGdalDrivers() {
  static std::once_flag once;
  std::call_once(once, [] { GDALAllRegister(); });
}

Status GdalError(const std::string& what) {
  return Status::Internal("GDAL could not " + what + ": " + CPLGetLastErrorMsg());
}

std::string UniqueMemoryPath(const std::string& stem, const std::string& extension) {
  static std::atomic<uint64_t> counter{0};
  return "/vsimem/bionic-" + stem + "-" + std::to_string(++counter) + extension;
}

StatusOr<std::string> TakeMemoryFile(const std::string& path) {
  vsi_l_offset length = 0;
  GByte* bytes = VSIGetMemFileBuffer(path.c_str(), &length, /*bUnlinkAndSeize=*/TRUE);
  if (bytes == nullptr) return Status::NotFound("GDAL wrote no " + path);
  std::string out(reinterpret_cast<const char*>(bytes), static_cast<size_t>(length));
  CPLFree(bytes);
  return out;
}

void RemoveMemoryFiles(const std::string& path) {
  const std::string dir = CPLGetPath(path.c_str());
  const std::string stem = CPLGetBasename(path.c_str());
  char** names = VSIReadDir(dir.c_str());
  for (int i = 0; names != nullptr && names[i] != nullptr; ++i) {
    const std::string name = names[i];
    // x.asc's sidecars are x.prj and x.asc.aux.xml; x-10.tif is another file.
    if (name.rfind(stem + ".", 0) == 0) VSIUnlink((dir + "/" + name).c_str());
  }
  CSLDestroy(names);
  VSIUnlink(path.c_str());
}

}  // namespace bionic::gis
