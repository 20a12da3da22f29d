#include "swingup/model/chain_config.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <vector>

#include "swingup/files/config_reader.hpp"

namespace swingup {

namespace {

// ChainParams' field names (InvalidParameter::field) to the plant file's keys.
struct FieldKey {
  const char* field;
  const char* key;
};
constexpr FieldKey kFieldKeys[] = {
    {"m", "mass"},           {"L", "length"},           {"r", "com"},         {"I", "inertia"},
    {"rotor_inertia", "rotor_inertia"}, {"gear_ratio", "gear_ratio"}, {"viscous", "viscous"},
    {"coulomb", "coulomb"},  {"coulomb_scale", "coulomb_scale"},      {"g", "gravity"},
    {"actuated", "actuated"}};

std::string key_of(const std::string& field) {
  const std::string base = field.substr(0, field.find('['));
  for (const FieldKey& f : kFieldKeys)
    if (base == f.field) return f.key + field.substr(base.size());
  return field;
}

template <int N>
Eigen::Matrix<double, N, 1> per_link(TableReader& t, const std::string& key, Range r, double def, bool required) {
  Eigen::Matrix<double, N, 1> v = Eigen::Matrix<double, N, 1>::Constant(def);
  if (!required && !t.has(key)) return v;
  const std::vector<double> x = t.number_list(key, r);
  if (static_cast<int>(x.size()) != N)
    t.fail(key, "has " + std::to_string(x.size()) + " entries; expected " + std::to_string(N) +
                    " (one per link, as many as plant.mass)");
  for (int i = 0; i < N; ++i) v(i) = x[i];
  return v;
}

}  // namespace

template <int N>
bool ChainModel<N>::fits(TableReader& t) {
  return t.has("mass") && static_cast<int>(t.number_list("mass", Range::any()).size()) == N;
}

// Called for ChainModel<2> also when plant.mass fits no chain: its count is then the error.
template <int N>
ChainParams<N> ChainModel<N>::read(TableReader& t) {
  if (t.has("mass")) {
    const int n = static_cast<int>(t.number_list("mass", Range::positive()).size());
    if (n != N) t.fail("mass", "has " + std::to_string(n) + " entries; expected 2 to 4 (one per link)");
  }
  ChainParams<N> p;
  p.m = per_link<N>(t, "mass", Range::positive(), 0, true);
  p.L = per_link<N>(t, "length", Range::positive(), 0, true);
  p.r = per_link<N>(t, "com", Range::non_negative(), 0, true);
  p.I = per_link<N>(t, "inertia", Range::positive(), 0, true);
  p.inertia_about = t.enum_or("inertia_about", InertiaAbout::CentreOfMass, kInertiaAboutNames);
  p.rotor_inertia = per_link<N>(t, "rotor_inertia", Range::non_negative(), 0, false);
  p.gear_ratio = per_link<N>(t, "gear_ratio", Range::positive(), 1, false);
  p.viscous = per_link<N>(t, "viscous", Range::non_negative(), 0, false);
  p.coulomb = per_link<N>(t, "coulomb", Range::non_negative(), 0, false);
  p.coulomb_form = t.enum_or("coulomb_form", CoulombForm::Tanh, kCoulombFormNames);
  p.coulomb_scale = t.number_or("coulomb_scale", p.coulomb_scale, Range::positive());
  p.g = t.number_or("gravity", p.g, Range::non_negative());
  p.zero = t.enum_or("angle_zero", AngleZero::Upright, kAngleZeroNames);
  const std::vector<double> act = t.number_list("actuated", Range::closed(1, N));
  if (act.empty()) t.fail("actuated", "is empty; expected the joints a motor drives, numbered 1 to " + std::to_string(N));
  for (double j : act) {
    if (j != std::floor(j)) t.fail("actuated", "= " + std::to_string(j) + " is not a joint number 1 to " + std::to_string(N));
    p.actuated[static_cast<int>(j) - 1] = true;
  }
  try {
    validate(p);
  } catch (const InvalidParameter& e) {
    t.fail(key_of(e.field), "= " + std::to_string(e.value) + " is outside " + e.range + " (" + e.what() + ")");
  }
  return p;
}
template struct ChainModel<2>;
template struct ChainModel<3>;
template struct ChainModel<4>;

namespace {

// The [plant] table read by the first registered model of its kind that fits it (by the
// first of the kind when none does: its reader says why).
AnyPlantParams read_any_params(TableReader& plant) {
  const std::string kind = plant.string_or("kind", "chain");
  std::vector<std::string> kinds;
  std::optional<AnyPlantParams> out;
  for_each_plant_model([&](auto tag) {
    using M = typename decltype(tag)::type;
    if (std::find(kinds.begin(), kinds.end(), M::kKind) == kinds.end()) kinds.push_back(M::kKind);
    if (!out && kind == M::kKind && M::fits(plant)) out = M::read(plant);
  });
  if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end()) {
    std::string allowed;
    for (const std::string& k : kinds) allowed += (allowed.empty() ? "\"" : ", \"") + k + "\"";
    plant.fail("kind", "= \"" + kind + "\" is not a plant kind; allowed: " + allowed);
  }
  for_each_plant_model([&](auto tag) {
    using M = typename decltype(tag)::type;
    if (!out && kind == M::kKind) out = M::read(plant);
  });
  return *out;
}

ChainCase read_case(TableReader& t, int n) {
  ChainCase c;
  c.start = t.angles("start", 2 * n);
  c.target = t.angles("target", 2 * n);
  c.torque_limit = t.number_or("torque_limit", 0.0, Range::non_negative());
  if (t.has("swing_up_window")) {
    const std::vector<double> w = t.numbers("swing_up_window", 2, Range::open_closed(0, 60));
    if (!(w[1] >= w[0])) t.fail("swing_up_window", "is not an interval [T_min, T_max] with T_min <= T_max");
    c.T_min = w[0], c.T_max = w[1];
  }
  t.finish();
  return c;
}

}  // namespace

bool is_chain_plant_file(const std::string& path) {
  try {
    const TomlDocument doc(path);
    TableReader root = doc.root();
    if (!root.has("plant")) return false;
    const TableReader plant = root.table("plant");
    return plant.has("actuated") && (plant.has("kind") || plant.has("mass"));  // none of them an APP key
  } catch (const ConfigError&) {
    return false;
  }
}

void refuse_plant_file(const std::string& path, const std::string& command_kind) {
  if (is_chain_plant_file(path))
    throw ConfigError(path, "", "is a plant file (docs/plants.md), not " + command_kind +
                                    "; plant files go to `swingup plant`, `swingup collocate` and `swingup roa`, and into a chain sweep's [[case]] tables");
}

ChainPlantConfig load_chain_config(const std::string& path) {
  const TomlDocument doc(path);
  TableReader root = doc.root();
  TableReader plant = root.table("plant");
  ChainPlantConfig out;
  out.file = path;
  out.name = plant.name_or("name", "");
  if (out.name.empty()) plant.fail("name", "missing; expected the plant's name");
  out.params = read_any_params(plant);
  plant.finish();
  TableReader cs = root.table("case");
  out.chain_case = read_case(cs, dof_of(out.params));
  root.finish();
  return out;
}

}  // namespace swingup
