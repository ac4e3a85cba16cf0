#pragma once
// The flight log under the simulator's names: the definition is slung/io/flight_log.hpp, shared
// with `slung fly`, which must not depend on the simulator.
#include "slung/io/flight_log.hpp"

namespace slung::sim {

using io::CsvTable;
using io::logColumns;
using io::LogRow;
using io::readCsv;
using io::writeLogCsv;
using io::writeLogHeader;
using io::writeLogRow;

}  // namespace slung::sim
