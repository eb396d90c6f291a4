// Rendering of `bearing-cert hardware`: one JSON object, readable text, and
// the ROS 2 parameters file (yaml-cpp) a formation-controller node loads.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "analysis/hardware.h"
#include "lib/formation.h"
#include "lib/robot_profile.h"

namespace bearing_cert {

/// The `hardware` object (docs/schema/hardware.json) without the envelope
/// keys; `certificate_sha256` is the SHA-256 of this object's compact dump
/// taken before that key is added.
nlohmann::json HardwareJson(const Formation& f, const ProfileSource& profile, const analysis::HardwareResult& r);

/// The readable report of the same.
/// The trajectory route's wall times, for the envelope's `timing` (empty
/// when the route was off): never inside HardwareJson, whose bytes are a
/// function of the input.
nlohmann::json HardwareTiming(const analysis::HardwareResult& r);

std::string HardwareText(const Formation& f, const ProfileSource& profile, const analysis::HardwareResult& r);

/// The ROS 2 parameters file: `node_name: ros__parameters: {...}` with the
/// gains, T, T_bar, the control rate, the verdict and the certificate's SHA-256.
std::string Ros2ParamsYaml(const analysis::HardwareResult& r, const RobotProfile& profile, const std::string& node_name,
                           const std::string& certificate_sha256, const std::string& input_sha256,
                           const std::string& profile_sha256);

}  // namespace bearing_cert
