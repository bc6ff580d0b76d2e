-- wrk script for fa-server: POSTs the JSON file named by $FA_BODY to /v1/plan on a keep-alive connection.
-- $FA_DELAY_MS (default 0) pauses each connection between requests (a paced client, not a saturating one).
-- Prints one RESULT line: latency percentiles, answers by status, socket errors, and 5xx other than 503 with
-- Retry-After (wrk itself only counts socket errors and >= 400 as "Non-2xx").
local f = assert(io.open(os.getenv("FA_BODY"), "r"))
wrk.method = "POST"
wrk.path = "/v1/plan"
wrk.body = f:read("*a")
f:close()
wrk.headers["Content-Type"] = "application/json"

local delay_ms = tonumber(os.getenv("FA_DELAY_MS") or "0")
if delay_ms > 0 then
  function delay()
    return delay_ms
  end
end

local threads = {}
function setup(thread)
  threads[#threads + 1] = thread
end

function init(args)
  statuses = {}
  bad = 0
end

function response(status, headers, body)
  local key = tostring(status)
  statuses[key] = (statuses[key] or 0) + 1
  if status >= 500 and (status ~= 503 or (headers["Retry-After"] or headers["retry-after"]) == nil) then
    bad = bad + 1
  end
end

function done(summary, latency, requests)
  local codes, bad_total = {}, 0
  for _, t in ipairs(threads) do
    for k, v in pairs(t:get("statuses")) do codes[k] = (codes[k] or 0) + v end
    bad_total = bad_total + t:get("bad")
  end
  local parts = {}
  for k, v in pairs(codes) do parts[#parts + 1] = k .. "=" .. v end
  table.sort(parts)
  local e = summary.errors
  io.write(string.format("RESULT requests=%d rps=%.1f p50_ms=%.3f p90_ms=%.3f p99_ms=%.3f max_ms=%.3f " ..
                         "connect_errors=%d read_errors=%d write_errors=%d timeouts=%d bad_5xx=%d statuses=%s\n",
    summary.requests, summary.requests / (summary.duration / 1e6), latency:percentile(50) / 1000,
    latency:percentile(90) / 1000, latency:percentile(99) / 1000, latency.max / 1000, e.connect, e.read, e.write,
    e.timeout, bad_total, table.concat(parts, ",")))
end
