#include "adept_sim/world/work_cell.h"

#include <cmath>
#include <sstream>

#include "somaplan/core/errors.h"

namespace somaplan::sim {

namespace {
constexpr double kPi = 3.14159265358979323846;
}

Eigen::Isometry3d location_frame(const TaughtLocation& l) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.translation() = l.position;
  t.linear() =
      Eigen::AngleAxisd(l.yaw_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return t;
}

Eigen::Isometry3d tool_pose(const TaughtLocation& l) {
  Eigen::Matrix3d down;
  // Columns: the tool's X, Y, Z in the location frame (X = y, Y = x, Z = -z).
  down << 0, 1, 0,  //
      1, 0, 0,      //
      0, 0, -1;
  Eigen::Isometry3d t = location_frame(l);
  t.linear() = t.linear() * down;
  return t;
}

WorkCell default_work_cell(double cubit_mm, const std::vector<std::string>& names) {
  WorkCell cell;
  const double c = cubit_mm;
  auto at = [&](double x, double y, double z) {
    TaughtLocation l;
    l.position = Eigen::Vector3d(x * c, y * c, z * c);
    return l;
  };
  int rows = 1;
  for (size_t i = 0; i < names.size(); ++i) {
    const int row = static_cast<int>(i / 7), col = static_cast<int>(i % 7);
    rows = row + 1;
    cell.locations[names[i]] = at((col - 3) * 8.0, -12.0 - 8.0 * row, 0);
  }
  cell.locations["centre"] = at(0, 6, 0);
  cell.locations["table"] = at(0, 24, 0);
  cell.locations["park"] = at(0, 0, 20);
  cell.surfaces.push_back({"main", -32 * c, (-16.0 - 8.0 * rows) * c, 32 * c, 14 * c, 0});
  cell.surfaces.push_back({"regrasp", -6 * c, 18 * c, 6 * c, 30 * c, 0});
  return cell;
}

namespace {

std::vector<std::string> words(const std::string& line) {
  std::istringstream in(line.substr(0, line.find('#')));
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

double number(const std::string& w, const std::string& where) {
  char* end = nullptr;
  const double v = std::strtod(w.c_str(), &end);
  if (w.empty() || *end || !std::isfinite(v))
    throw InputError("bad_number", where, "'" + w + "' is not a number");
  return v;
}

}  // namespace

void read_locations(const std::string& text, const std::string& file, WorkCell& cell) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    const std::string where = file + ", line " + std::to_string(n);
    const std::vector<std::string> w = words(line);
    if (w.empty()) continue;
    if (w[0] == "location") {
      if (w.size() != 6)
        throw InputError("bad_location", where, "expected: location NAME x y z yaw");
      TaughtLocation l;
      l.position = Eigen::Vector3d(number(w[2], where), number(w[3], where), number(w[4], where));
      l.yaw_deg = number(w[5], where);
      const double q = l.yaw_deg / 90.0;
      if (std::fabs(q - std::round(q)) > 1e-9)
        throw InputError("bad_location", where,
                         "yaw " + w[5] +
                             " is not a multiple of 90 degrees (the simulator's parts stay "
                             "square to the tables)");
      std::string name = w[1];
      for (char& ch : name) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
      cell.locations[name] = l;
    } else if (w[0] == "surface") {
      if (w.size() != 7)
        throw InputError("bad_surface", where, "expected: surface NAME x0 y0 x1 y1 z");
      Surface s{w[1],
                number(w[2], where),
                number(w[3], where),
                number(w[4], where),
                number(w[5], where),
                number(w[6], where)};
      if (!(s.x0 < s.x1 && s.y0 < s.y1))
        throw InputError("bad_surface", where, "needs x0 < x1 and y0 < y1");
      bool replaced = false;
      for (Surface& old : cell.surfaces)
        if (old.name == s.name) {
          old = s;
          replaced = true;
        }
      if (!replaced) cell.surfaces.push_back(s);
    } else {
      throw InputError("bad_line", where, "expected 'location' or 'surface', not '" + w[0] + "'");
    }
  }
}

void read_gripper(const std::string& text, const std::string& file, Gripper& g) {
  std::istringstream in(text);
  int n = 0;
  for (std::string line; std::getline(in, line);) {
    ++n;
    const std::string where = file + ", line " + std::to_string(n);
    const std::vector<std::string> w = words(line);
    if (w.empty()) continue;
    if (w.size() != 2) throw InputError("bad_gripper", where, "expected: KEY VALUE");
    const double v = number(w[1], where);
    if (!(v > 0)) throw InputError("bad_gripper", where, w[0] + " must be positive");
    if (w[0] == "finger_thickness")
      g.finger_thickness = v;
    else if (w[0] == "finger_width")
      g.finger_width = v;
    else if (w[0] == "finger_length")
      g.finger_length = v;
    else if (w[0] == "body_x")
      g.body_x = v;
    else if (w[0] == "body_y")
      g.body_y = v;
    else if (w[0] == "body_z")
      g.body_z = v;
    else
      throw InputError("bad_gripper", where, "unknown key '" + w[0] + "'");
  }
}

}  // namespace somaplan::sim
