// The executive's trace as JSON Lines (docs/trace.md): every status
// transition, exception record and mission state change, one JSON object a
// line, with a sequence number contiguous over the writer's life. ROS-free;
// the executive node feeds it from the network's trace sink and its own
// mission events.
#ifndef SSTAR_MISSION_TRACE_WRITER_H
#define SSTAR_MISSION_TRACE_WRITER_H

#include <sstar_core/exception.h>
#include <sstar_core/trace.h>

#include <cstdint>
#include <ostream>
#include <string_view>

namespace sstar::mission {

class TraceWriter {
 public:
  /// Writes to `out` (not owned; it must outlive the writer). Not
  /// thread-safe: the caller serialises the calls (the executive drains
  /// the network's TraceBuffer on one thread).
  explicit TraceWriter(std::ostream& out) : out_(out) {}

  /// A status transition of an instance of mission `mission_id` (0: a
  /// supporting behaviour shared by all missions). Exception records that
  /// arrive through the network's trace go through exception().
  void transition(const TraceRecord& record, uint64_t mission_id);
  /// An exception record, at its own stamp.
  void exception(const ExceptionRecord& record, uint64_t mission_id);
  /// A change of a mission's state (`state`: "running", "succeeded", ...).
  void mission(Time t, uint64_t mission_id, std::string_view name, std::string_view state,
               std::string_view message);

  /// The sequence number of the last line written (0 before the first).
  uint64_t lastSeq() const { return seq_; }

 private:
  void begin(Time t, const char* event);

  std::ostream& out_;
  uint64_t seq_ = 0;
};

}  // namespace sstar::mission

#endif  // SSTAR_MISSION_TRACE_WRITER_H
