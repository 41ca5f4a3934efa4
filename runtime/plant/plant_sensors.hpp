// Computes a network's measured sensors (plant_measurement.hpp) on a dynamics model: resolves the
// requested names once, when the plant is loaded, then fills the values from the kinematics and
// contact forces at each evaluation without allocating. Internal to the runtime (it sees Eigen
// and the dynamics library; generated code does not).
#pragma once

#include <span>
#include <string>
#include <vector>

#include "dynamics/contact.hpp"
#include "dynamics/data.hpp"
#include "dynamics/model.hpp"
#include "dynamics/terrain.hpp"
#include "runtime/plant/plant_measurement.hpp"

namespace dyson::runtime::plant {

class PlantSensors {
 public:
  // Throws RunError naming the plant for a target or quantity the model does not have (the
  // compiler checked them; a mismatch means the model changed since).
  PlantSensors(const dynamics::Model& model, const dynamics::ContactModel& contacts,
               std::span<const MeasurementRequest> requests, const std::string& plant_name);

  std::size_t size() const { return sensors_.size(); }
  // True when some measurement needs the contact forces (ContactModel::compute).
  bool needs_contacts() const { return needs_contacts_; }

  // The values, in request order, from `data` after forward_kinematics(q, v), and `contact`
  // from ContactModel::compute at the same state (read only when needs_contacts()).
  void measure(const dynamics::Model& model, const dynamics::Terrain& terrain,
               const dynamics::Data& data, const dynamics::ContactOutput& contact, const double* q,
               double* out) const;

 private:
  struct Sensor {
    Measurement what;
    int index;        // body, contact point or joint (== body) index
    int first_point;  // link contact sums: a range of point_lists_
    int num_points;
  };
  std::vector<Sensor> sensors_;
  std::vector<int> point_lists_;  // contact point indices per link, for link contact sums
  bool needs_contacts_ = false;
};

}  // namespace dyson::runtime::plant
