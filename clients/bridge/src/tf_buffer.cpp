#include "followahead/bridge/tf_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <unordered_set>

namespace followahead::bridge {
namespace {

// tf2 walks at most this many parents before it calls the tree a loop.
constexpr int kMaxDepth = 1000;

std::string seconds(std::int64_t ns) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6f", static_cast<double>(ns) * 1e-9);
  return buf;
}

std::string stripSlash(std::string f) {
  if (!f.empty() && f.front() == '/') f.erase(0, 1);
  return f;
}

}  // namespace

RigidTransform RigidTransform::operator*(const RigidTransform& b) const {
  RigidTransform out;
  out.rotation = (rotation * b.rotation).normalized();
  out.translation = rotation * b.translation + translation;
  return out;
}

RigidTransform RigidTransform::inverse() const {
  RigidTransform out;
  out.rotation = rotation.conjugate();
  out.translation = -(out.rotation * translation);
  return out;
}

double RigidTransform::yaw() const {
  const auto& q = rotation;
  return std::atan2(2.0 * (q.w() * q.z() + q.x() * q.y()), 1.0 - 2.0 * (q.y() * q.y() + q.z() * q.z()));
}

TfBuffer::TfBuffer(double cache_time) {
  if (!(cache_time > 0.0) || !std::isfinite(cache_time))
    throw std::invalid_argument("tf cache_time must be > 0");
  cache_ns_ = static_cast<std::int64_t>(cache_time * 1e9);
}

std::string TfBuffer::add(StampedTransform t, bool is_static) {
  t.parent = stripSlash(std::move(t.parent));
  t.child = stripSlash(std::move(t.child));
  if (t.parent.empty() || t.child.empty()) return "a transform with an empty frame id";
  if (t.parent == t.child) return "a transform from frame '" + t.child + "' to itself";
  const auto& v = t.transform.translation;
  auto& q = t.transform.rotation;
  if (!v.allFinite() || !q.coeffs().allFinite()) {
    return "a transform " + t.parent + " -> " + t.child + " that is not finite";
  }
  if (std::abs(q.squaredNorm() - 1.0) > 1e-5) {
    return "a transform " + t.parent + " -> " + t.child + " whose quaternion is not normalised";
  }
  q.normalize();
  if (!is_static && t.stamp_ns <= 0) return "a transform " + t.parent + " -> " + t.child + " without a stamp";

  auto it = edges_.find(t.child);
  if (it == edges_.end()) {
    it = edges_.emplace(t.child, Edge{t.parent, is_static, {}}).first;
  } else if (it->second.parent != t.parent || it->second.is_static != is_static) {
    // A new parent (or static <-> dynamic): the old samples describe another edge.
    it->second = Edge{t.parent, is_static, {}};
  }
  named_.insert(t.parent);
  named_.insert(t.child);
  Edge& e = it->second;
  if (is_static) {
    e.samples.assign(1, Sample{t.stamp_ns, t.transform});
    return "";
  }
  if (!e.samples.empty() && t.stamp_ns < e.samples.back().stamp_ns - cache_ns_) {
    return "a transform " + t.parent + " -> " + t.child + " older than the " + seconds(cache_ns_) + " s kept";
  }
  auto pos = std::lower_bound(e.samples.begin(), e.samples.end(), t.stamp_ns,
                              [](const Sample& s, std::int64_t v) { return s.stamp_ns < v; });
  if (pos != e.samples.end() && pos->stamp_ns == t.stamp_ns) {
    pos->transform = t.transform;  // the same time again: the newer message wins
  } else {
    e.samples.insert(pos, Sample{t.stamp_ns, t.transform});
  }
  const std::int64_t oldest_kept = e.samples.back().stamp_ns - cache_ns_;
  while (e.samples.size() > 1 && e.samples.front().stamp_ns < oldest_kept) e.samples.pop_front();
  return "";
}

TfLookup TfBuffer::edgeAt(const std::string& child, const Edge& e, std::optional<std::int64_t> t) const {
  TfLookup r;
  if (e.is_static) {
    r.transform = e.samples.front().transform;
    return r;
  }
  const auto& s = e.samples;
  if (!t || *t == s.back().stamp_ns) {
    r.transform = s.back().transform;
    r.stamp_ns = s.back().stamp_ns;
    return r;
  }
  auto fail = [&](TfError error, const char* which, std::int64_t limit) {
    r.error = error;
    r.limit_ns = limit;
    r.message = std::string("Lookup would require extrapolation into the ") + which + ".  Requested time " +
                seconds(*t) + " but the " + (error == TfError::ExtrapolationFuture ? "latest" : "earliest") +
                " data is at time " + seconds(limit) + ", when looking up transform from frame [" + child +
                "] to frame [" + e.parent + "]";
    return r;
  };
  if (*t > s.back().stamp_ns) return fail(TfError::ExtrapolationFuture, "future", s.back().stamp_ns);
  if (*t < s.front().stamp_ns) return fail(TfError::ExtrapolationPast, "past", s.front().stamp_ns);
  auto hi = std::lower_bound(s.begin(), s.end(), *t,
                             [](const Sample& a, std::int64_t v) { return a.stamp_ns < v; });
  r.stamp_ns = *t;
  if (hi->stamp_ns == *t) {
    r.transform = hi->transform;
    return r;
  }
  auto lo = std::prev(hi);
  const double w = static_cast<double>(*t - lo->stamp_ns) / static_cast<double>(hi->stamp_ns - lo->stamp_ns);
  r.transform.translation = (1.0 - w) * lo->transform.translation + w * hi->transform.translation;
  r.transform.rotation = lo->transform.rotation.slerp(w, hi->transform.rotation).normalized();
  return r;
}

TfLookup TfBuffer::lookup(const std::string& target_in, const std::string& source_in,
                          std::optional<std::int64_t> time_ns) const {
  const std::string target = stripSlash(target_in), source = stripSlash(source_in);
  TfLookup r;
  if (target == source) {
    r.stamp_ns = time_ns.value_or(0);
    return r;
  }
  for (const auto* f : {&target, &source}) {
    if (!hasFrame(*f)) {
      r.error = TfError::UnknownFrame;
      r.message = "\"" + *f + "\" passed to lookupTransform argument " +
                  (f == &target ? "target_frame" : "source_frame") + " does not exist";
      return r;
    }
  }
  // Both frames' ways up to their roots.
  auto chain = [&](const std::string& from, std::vector<const std::string*>& frames, bool& loop) {
    frames.push_back(&from);
    const std::string* f = &from;
    for (int depth = 0;; ++depth) {
      auto it = edges_.find(*f);
      if (it == edges_.end()) return;
      if (depth >= kMaxDepth) {
        loop = true;
        return;
      }
      f = &it->second.parent;
      frames.push_back(f);
    }
  };
  std::vector<const std::string*> up_source, up_target;
  bool loop = false;
  chain(source, up_source, loop);
  chain(target, up_target, loop);
  if (loop) {
    r.error = TfError::Loop;
    r.message = "the transforms between " + source + " and " + target + " form a loop";
    return r;
  }
  // The first frame on the source's way that is also on the target's: the common ancestor.
  std::unordered_set<std::string> on_target;
  for (const auto* f : up_target) on_target.insert(*f);
  std::size_t ancestor_at = up_source.size();
  for (std::size_t i = 0; i < up_source.size(); ++i) {
    if (on_target.count(*up_source[i])) {
      ancestor_at = i;
      break;
    }
  }
  if (ancestor_at == up_source.size()) {
    r.error = TfError::NotConnected;
    r.message = "Could not find a connection between '" + target + "' and '" + source +
                "' because they are not part of the same tree. Tf has two or more unconnected trees.";
    return r;
  }
  const std::string& ancestor = *up_source[ancestor_at];
  std::vector<const std::string*> source_edges(up_source.begin(), up_source.begin() + ancestor_at);
  std::vector<const std::string*> target_edges;
  for (const auto* f : up_target) {
    if (*f == ancestor) break;
    target_edges.push_back(f);
  }

  // Time unset: the newest time every dynamic edge on the way has (tf2's latest common time).
  std::optional<std::int64_t> t = time_ns;
  if (!t) {
    std::optional<std::int64_t> common;
    for (const auto* list : {&source_edges, &target_edges}) {
      for (const auto* f : *list) {
        const Edge& e = edges_.at(*f);
        if (!e.is_static)
          common = std::min(common.value_or(e.samples.back().stamp_ns), e.samples.back().stamp_ns);
      }
    }
    t = common;  // still unset: static all the way
  }
  // ancestor <- source and ancestor <- target, composed edge by edge from the ancestor down.
  auto compose = [&](const std::vector<const std::string*>& edges, RigidTransform& out) {
    for (auto it = edges.rbegin(); it != edges.rend(); ++it) {
      TfLookup e = edgeAt(**it, edges_.at(**it), t);
      if (!e) return e;
      out = out * e.transform;
    }
    return TfLookup{};
  };
  RigidTransform ancestor_source, ancestor_target;
  if (TfLookup e = compose(source_edges, ancestor_source); !e) return e;
  if (TfLookup e = compose(target_edges, ancestor_target); !e) return e;
  r.transform = ancestor_target.inverse() * ancestor_source;
  r.stamp_ns = t.value_or(0);
  return r;
}

bool TfBuffer::hasFrame(const std::string& frame) const {
  const std::string f = stripSlash(frame);
  return named_.count(f) > 0;
}

std::vector<std::string> TfBuffer::frames() const {
  std::vector<std::string> out(named_.begin(), named_.end());
  std::sort(out.begin(), out.end());
  return out;
}

void TfBuffer::clear() {
  edges_.clear();
  named_.clear();
}

}  // namespace followahead::bridge
