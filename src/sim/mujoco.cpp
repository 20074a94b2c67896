#include "reemvs/sim/mujoco.hpp"

#include <array>
#include <atomic>
#include <cctype>
#include <vector>
#include <set>
#include <fstream>
#include <mutex>
#include <sstream>
#include <unistd.h>

#include "reemvs/core/errors.hpp"
#include "reemvs/core/file_read.hpp"

namespace reemvs {
namespace {

thread_local std::string t_last_warning;

void onMujocoError(const char* msg) { throw MujocoError(std::string("MuJoCo error: ") + msg); }
void onMujocoWarning(const char* msg) { t_last_warning = msg; }

const char* warningName(int i) {
  switch (i) {
    case mjWARN_INERTIA: return "inertia too small";
    case mjWARN_CONTACTFULL: return "contact buffer full";
    case mjWARN_CNSTRFULL: return "constraint buffer full";
    case mjWARN_VGEOMFULL: return "visual geom buffer full";
    case mjWARN_BADQPOS: return "bad qpos (simulation unstable)";
    case mjWARN_BADQVEL: return "bad qvel (simulation unstable)";
    case mjWARN_BADQACC: return "bad qacc (simulation unstable)";
    case mjWARN_BADCTRL: return "bad ctrl";
    default: return "warning";
  }
}

}  // namespace

void installMujocoHandlers() {
  static std::once_flag once;
  std::call_once(once, [] {
    mju_user_error = onMujocoError;
    mju_user_warning = onMujocoWarning;
  });
}

std::string takeMujocoWarning() {
  std::string w;
  w.swap(t_last_warning);
  return w;
}

namespace {
// Each value of an attribute whose name starts with `prefix` (file, and a cube
// texture's fileright, fileleft, ...) in the XML text, with the offset it is
// at: name="value", blanks allowed around '=' (a plain scan: std::regex
// recurses per character and overflows the stack on megabytes of text).
std::vector<std::pair<size_t, std::string>> attributeValues(const std::string& text, const std::string& prefix) {
  std::vector<std::pair<size_t, std::string>> out;
  for (size_t at = text.find(prefix); at != std::string::npos; at = text.find(prefix, at + 1)) {
    const bool word_start = at == 0 || std::isspace(static_cast<unsigned char>(text[at - 1]));
    size_t i = at + prefix.size();
    while (i < text.size() && std::isalpha(static_cast<unsigned char>(text[i]))) ++i;
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (!word_start || i >= text.size() || text[i] != '=') continue;
    ++i;
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
    if (i >= text.size() || (text[i] != '"' && text[i] != '\'')) continue;
    const size_t end = text.find(text[i], i + 1);
    if (end == std::string::npos) break;
    out.emplace_back(at, text.substr(i + 1, end - i - 1));
  }
  return out;
}

// The MJCF file's text, and that of the files it includes, checked: each a
// regular file (MuJoCo would block forever reading a FIFO), read without
// blocking, the MJCF text at most kMaxModelTextBytes in all; every other file
// an attribute names (mesh, texture, a cube texture's faces) that exists
// must be a regular file too.  An include is looked for beside the including
// file and beside the top file (MuJoCo 2.2.2 resolves nested includes
// against the top file's directory).
void checkModelFiles(const std::filesystem::path& mjcf) {
  namespace fs = std::filesystem;
  std::uintmax_t text_bytes = 0;
  std::vector<fs::path> todo{mjcf};
  std::set<fs::path> seen;
  const fs::path top_dir = mjcf.parent_path();
  std::vector<fs::path> asset_dirs{top_dir};
  const auto notRegular = [](const fs::path& p) {
    std::error_code ec;
    const auto st = fs::status(p, ec);
    return fs::exists(st) && !fs::is_regular_file(st);
  };
  while (!todo.empty()) {
    const fs::path f = todo.back();
    todo.pop_back();
    if (!seen.insert(f.lexically_normal()).second) continue;
    const FileRead r = readRegularFile(f, kMaxModelTextBytes - text_bytes);
    switch (r.status) {
      case FileRead::Status::Ok: break;
      case FileRead::Status::Missing: throw ModelError(f.string() + ": model file not found");
      case FileRead::Status::NotRegular: throw ModelError(f.string() + ": " + r.error + ": not a model");
      case FileRead::Status::TooLarge:
        throw ModelError(f.string() + ": the model's MJCF text exceeds " + std::to_string(kMaxModelTextBytes) +
                         " bytes (the cap that bounds its compile time and memory)");
      case FileRead::Status::Unreadable: throw ModelError(f.string() + ": cannot read the model: " + r.error);
    }
    text_bytes += r.text.size();
    const std::string& text = r.text;
    for (const char* dir : {"meshdir", "texturedir", "assetdir"})
      for (const auto& [at, v] : attributeValues(text, dir)) asset_dirs.push_back(top_dir / v);
    for (const auto& [at, v] : attributeValues(text, "file")) {
      const fs::path name = v;
      const size_t tag = text.rfind('<', at);
      if (tag != std::string::npos && text.compare(tag, 8, "<include") == 0) {
        bool found = false;
        for (const fs::path& d : {f.parent_path(), top_dir}) {
          const fs::path inc = name.is_absolute() ? name : d / name;
          std::error_code ec;
          if (notRegular(inc)) throw ModelError(inc.string() + ": not a regular file (a directory, FIFO or device), included by " + f.string());
          if (fs::is_regular_file(inc, ec)) {
            todo.push_back(inc);
            found = true;
          }
        }
        if (!found) throw ModelError(f.string() + ": included file not found: " + v);
        continue;
      }
      for (const fs::path& d : asset_dirs) {
        const fs::path a = name.is_absolute() ? name : d / name;
        if (notRegular(a)) throw ModelError(a.string() + ": not a regular file (a directory, FIFO or device), named by " + f.string());
      }
    }
  }
}
}  // namespace

ModelPtr loadModel(const std::filesystem::path& mjcf) {
  installMujocoHandlers();
  checkModelFiles(mjcf);
  char err[1024] = {0};
  mjModel* m = nullptr;
  try {
    m = mj_loadXML(mjcf.c_str(), nullptr, err, sizeof(err));
  } catch (const MujocoError& e) {
    throw ModelError(mjcf.string() + ": " + e.what());
  }
  if (!m) throw ModelError(mjcf.string() + ": " + err);
  if (err[0] != '\0') {
    const std::string text = err;
    mj_deleteModel(m);
    throw ModelError(mjcf.string() + ": MuJoCo compiler warning: " + text);
  }
  return ModelPtr(m, MjModelDeleter{});
}

ModelPtr loadModelFromString(const std::string& xml, const std::filesystem::path& dir) {
  // MuJoCo 2.2.2 loads XML only from files (mj_loadXML); the virtual file
  // system is for assets.  Write a private temporary file next to the assets.
  static std::atomic<int> counter{0};
  const auto base = dir.empty() ? std::filesystem::temp_directory_path() : dir;
  const auto path = base / (".reemvs_inline_" + std::to_string(::getpid()) + "_" +
                            std::to_string(counter++) + ".xml");
  {
    std::ofstream f(path);
    f << xml;
  }
  try {
    auto m = loadModel(path);
    std::filesystem::remove(path);
    return m;
  } catch (...) {
    std::filesystem::remove(path);
    throw;
  }
}

DataPtr makeData(const mjModel& m) {
  mjData* d = mj_makeData(&m);
  if (!d) throw ModelError("mj_makeData failed");
  return DataPtr(d);
}

void computePositions(const mjModel& m, mjData& d) {
  mj_kinematics(&m, &d);
  mj_comPos(&m, &d);
  mj_camlight(&m, &d);
}

int requireId(const mjModel& m, mjtObj type, const std::string& name) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) throw ModelError("model has no " + std::string(mju_type2Str(type)) + " named '" + name + "'");
  return id;
}

int warningCount(const mjData& d) {
  int n = 0;
  for (int i = 0; i < mjNWARNING; ++i) n += d.warning[i].number;
  return n;
}

std::string describeNewWarnings(const mjData& d, const int* counts_before) {
  std::ostringstream s;
  for (int i = 0; i < mjNWARNING; ++i) {
    if (d.warning[i].number > counts_before[i]) {
      if (s.tellp() > 0) s << "; ";
      s << "MuJoCo warning: " << warningName(i) << " (info " << d.warning[i].lastinfo << ")";
    }
  }
  return s.str();
}

}  // namespace reemvs
