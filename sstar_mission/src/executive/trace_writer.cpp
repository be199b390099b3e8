#include "sstar_mission/trace_writer.h"

#include <cmath>
#include <cstdio>

#include "sstar_mission/ir.h"

namespace sstar::mission {
namespace {

// Seconds with nanosecond resolution, the shortest form that reads back
// exactly ("%.9f" then trailing zeros dropped).
void writeSeconds(std::ostream& os, Time t) {
  const int64_t ns = t.count();
  char buf[48];
  const int64_t whole = ns / 1000000000, frac = ns % 1000000000;
  int n = std::snprintf(buf, sizeof buf, "%s%lld.%09lld", ns < 0 && whole == 0 ? "-" : "",
                        static_cast<long long>(whole), static_cast<long long>(frac < 0 ? -frac : frac));
  while (n > 0 && buf[n - 1] == '0') --n;
  if (n > 0 && buf[n - 1] == '.') ++n;  // keep one digit after the point: "3.0"
  os.write(buf, n);
}

void writeValue(std::ostream& os, const Value& v) {
  if (const std::string* s = v.asString()) {
    ir::writeJsonString(os, *s);
    return;
  }
  if (v.kind() == Value::Kind::Bool) {
    os << (v.boolean() ? "true" : "false");
    return;
  }
  if (v.kind() == Value::Kind::Int) {
    os << v.integer();
    return;
  }
  const double d = v.number();
  if (!std::isfinite(d)) {  // JSON has no NaN or infinities
    os << "null";
    return;
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", d);
  os << buf;
}

}  // namespace

void TraceWriter::begin(Time t, const char* event) {
  out_ << "{\"seq\":" << ++seq_ << ",\"t\":";
  writeSeconds(out_, t);
  out_ << ",\"event\":\"" << event << '"';
}

void TraceWriter::transition(const TraceRecord& r, uint64_t mission_id) {
  if (r.kind == TraceEvent::Kind::Exception) {
    exception(r.exception, mission_id);
    return;
  }
  begin(r.time, "transition");
  out_ << ",\"mission_id\":" << mission_id << ",\"instance\":";
  ir::writeJsonString(out_, r.instance);
  out_ << ",\"behaviour\":";
  ir::writeJsonString(out_, r.behaviour);
  out_ << ",\"from\":\"" << stateName(r.from) << "\",\"to\":\"" << stateName(r.to)
       << "\",\"inhibitions\":" << r.inhibitions << "}\n";
}

void TraceWriter::exception(const ExceptionRecord& e, uint64_t mission_id) {
  begin(e.stamp, "exception");
  out_ << ",\"mission_id\":" << mission_id << ",\"exception_seq\":" << e.seq << ",\"kind\":\""
       << exceptionKindName(e.kind) << "\",\"source\":";
  ir::writeJsonString(out_, e.source);
  out_ << ",\"what\":";
  ir::writeJsonString(out_, e.what);
  out_ << ",\"values\":{";
  for (size_t i = 0; i < e.values.size(); ++i) {
    if (i) out_ << ',';
    ir::writeJsonString(out_, e.values[i].first);
    out_ << ':';
    writeValue(out_, e.values[i].second);
  }
  out_ << "}}\n";
}

void TraceWriter::mission(Time t, uint64_t mission_id, std::string_view name, std::string_view state,
                          std::string_view message) {
  begin(t, "mission");
  out_ << ",\"mission_id\":" << mission_id << ",\"name\":";
  ir::writeJsonString(out_, name);
  out_ << ",\"state\":";
  ir::writeJsonString(out_, state);
  out_ << ",\"message\":";
  ir::writeJsonString(out_, message);
  out_ << "}\n";
}

}  // namespace sstar::mission
