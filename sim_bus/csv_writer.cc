#include "sim_bus/csv_writer.h"

#include <cerrno>
#include <charconv>
#include <cstring>

namespace mrm::sim {

CsvWriter::~CsvWriter() {
  if (f_) {
    std::fclose(f_);
    std::remove(tmp_.c_str());
  }
}

std::string CsvWriter::header(int joints) {
  std::string h = "t";
  static const char* const kCols[] = {"q", "q_des", "qdot", "qdot_des", "tau", "tau_f", "x3", "dist"};
  for (int j = 1; j <= joints; ++j) {
    for (const char* c : kCols) h += "," + std::string(c) + std::to_string(j);
  }
  return h + "\n";
}

bool CsvWriter::open(const std::string& path, int joints, std::string* error) {
  path_ = path;
  tmp_ = path + ".tmp";
  f_ = std::fopen(tmp_.c_str(), "wb");
  if (!f_) {
    *error = "cannot create " + tmp_ + ": " + std::strerror(errno);
    return false;
  }
  const std::string h = header(joints);
  std::memcpy(buf_, h.data(), h.size());
  used_ = h.size();
  return true;
}

void CsvWriter::flush_buffer() {
  if (used_ > 0) std::fwrite(buf_, 1, used_, f_);
  used_ = 0;
}

void CsvWriter::write(const CycleRecord& r) {
  if (used_ + 64 * (1 + 8 * r.n) > sizeof(buf_)) flush_buffer();
  // Shortest round-trip representation: exact, and the fastest formatter.
  auto put = [this](double v, char sep) {
    char* end = std::to_chars(buf_ + used_, buf_ + sizeof(buf_), v).ptr;
    *end++ = sep;
    used_ = static_cast<size_t>(end - buf_);
  };
  put(r.t, ',');
  for (int i = 0; i < r.n; ++i) {
    const JointCycle& j = r.joint[i];
    const bool last = (i == r.n - 1);
    put(j.q, ',');
    put(j.q_des, ',');
    put(j.qdot, ',');
    put(j.qdot_des, ',');
    put(j.tau_nm, ',');
    put(j.tau_sensor_nm, ',');
    put(j.x3, ',');
    put(j.disturbance_nm, last ? '\n' : ',');
  }
}

bool CsvWriter::close(std::string* error) {
  if (!f_) return true;
  flush_buffer();
  const bool ok = std::ferror(f_) == 0;
  const bool closed = std::fclose(f_) == 0;
  f_ = nullptr;
  if (!ok || !closed) {
    *error = "write error on " + tmp_;
    std::remove(tmp_.c_str());
    return false;
  }
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0) {
    *error = "cannot rename " + tmp_ + " to " + path_ + ": " + std::strerror(errno);
    return false;
  }
  return true;
}

}  // namespace mrm::sim
