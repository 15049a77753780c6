// GDAL's plumbing for the gis files: its drivers registered once, its errors as a Status, and
// its in-memory files (/vsimem/): drivers write there, and the bytes are taken out for an HTTP
// answer or an atomic write, so no export leaves a half-written file on disk.
#pragma once

#include <string>

#include "core/status.h"

namespace bionic::gis {

// GDAL's drivers, registered once per process.
void RegisterGdalDrivers();

// Internal: "GDAL could not WHAT: <GDAL's last error on this thread>".
Status GdalError(const std::string& what);

// "/vsimem/bionic-<stem>-<n><extension>", unique in the process.
std::string UniqueMemoryPath(const std::string& stem, const std::string& extension);

// The file's bytes; the memory file is removed either way. NotFound when there is none.
StatusOr<std::string> TakeMemoryFile(const std::string& path);

// Removes PATH and the memory files beside it named STEM.* (a driver's sidecars).
void RemoveMemoryFiles(const std::string& path);

}  // namespace bionic::gis
