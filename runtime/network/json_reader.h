#pragma once
// svZeroDSolver's network JSON format as an input (docs/network.md "The file"): `simulation_parameters`,
// `vessels`, `junctions` (by vessel ids or block names), `boundary_conditions`, `initial_condition(_d)`.
// `_`-prefixed keys are comments; any other key the format does not have is an error. Units are the file's own.
// Every error is an InputError of one line naming the file, the block and the key. Limits: files up to
// kMaxFileBytes, networks up to kMaxBlocks blocks (larger inputs are refused before they are parsed or built).
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "runtime/network/block_values.h"
#include "runtime/network/model.h"
#include "runtime/network/simulation.h"

namespace vasotone::network {

constexpr std::size_t kMaxFileBytes = 32u << 20;  // 32 MiB (a 100 000-vessel model is about 25 MB)
constexpr std::size_t kMaxBlocks = 100000;
constexpr int kMaxDepth = 64;  // JSON nesting (the format needs 4)

struct NetworkFile {
  std::unique_ptr<NetworkModel> model;
  SimulationParameters simulation;
  State initial;  // zero unless initial_condition / initial_condition_d give values
};

NetworkFile read_network_file(const std::string& path);
// `source` names the input in messages.
NetworkFile read_network_text(const std::string& text, const std::string& source);

// A block the caller builds instead of the factory (a study's active vessel, its inflow scaled to the heart rate;
// runtime/global/file_network.h): called with every vessel's and boundary condition's values before the factory; returns
// null to leave the block to the factory. Values it does not take are refused as usual.
using BlockMaker = std::function<std::unique_ptr<Element>(BlockValues&)>;
NetworkFile read_network_text(const std::string& text, const std::string& source, const BlockMaker& maker);

}  // namespace vasotone::network
