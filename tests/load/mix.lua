-- wrk script for tests/load/load.sh: a fixed mix of valid plans, invalid bodies and oversized bodies, picked
-- round-robin from a table (deterministic; no randomness). Counts answers by status per thread; a 5xx other
-- than 503-with-Retry-After is a failure. Reads LOAD_BIG_KB (size of the oversized body) and LOAD_DELAY_MS
-- (pause before each request; 0 = saturation, > 0 = steady soak rate) from the environment.

local big_kb = tonumber(os.getenv("LOAD_BIG_KB") or "80")
local delay_ms = tonumber(os.getenv("LOAD_DELAY_MS") or "0")

local function history(x0, y0, n)
  local s = {}
  for i = 0, n - 1 do
    s[#s + 1] = string.format('{"t":%.2f,"x":%.3f,"y":%.3f,"theta":0.0}', 10 + 0.5 * i, x0 + 0.3 * i, y0)
  end
  return "[" .. table.concat(s, ",") .. "]"
end

local free = '{"robot":{"x":0,"y":0,"theta":0},"human":{"history":' .. history(1.0, 0.0, 4) .. '},'
local on_map = '{"robot":{"x":-2.0,"y":-0.5,"theta":0},"human":{"history":' .. history(-0.5, -0.5, 4) .. '},' ..
               '"map":{"id":"turtlebot3_world"},'
local json = {["Content-Type"] = "application/json"}

-- {weight, method, path, body, headers}
local mix = {
  {6, "POST", "/v1/plan", free .. '"options":{"expansions":100,"tree":"none"}}', json},
  {3, "POST", "/v1/plan", on_map .. '"options":{"method":"mcts_drl","expansions":364,"tree":"full"}}', json},
  {2, "POST", "/v1/plan", on_map .. '"options":{"method":"mcts","expansions":200,"tree":"path","seed":3}}', json},
  {1, "POST", "/v1/plan", free .. '"options":{"method":"drl","tree":"none"}}', json},
  -- invalid: malformed JSON (400), schema violation (400), impossible (422), unknown map (404), wrong type (415)
  {1, "POST", "/v1/plan", '{"robot": {"x": 0, "y"', json},
  {1, "POST", "/v1/plan", '{"robot":{"x":"zero","y":0,"theta":0},"human":{"history":[]}}', json},
  {1, "POST", "/v1/plan", '{"robot":{"x":0,"y":0,"theta":0},"human":{"history":' ..
                           '[{"t":2,"x":0,"y":0},{"t":1,"x":1,"y":0}]}}', json},
  {1, "POST", "/v1/plan", free .. '"map":{"id":"no_such_map"}}', json},
  {1, "POST", "/v1/plan", free .. '"options":{"expansions":1e12}}', json},
  {1, "POST", "/v1/plan", "robot=0", {["Content-Type"] = "text/plain"}},
  -- oversized: more than the server's --max-body-kb (413)
  {1, "POST", "/v1/plan", '{"pad":"' .. string.rep("x", big_kb * 1024) .. '"}', json},
  {1, "GET", "/v1/maps", nil, nil},
}

local requests = {}
for _, m in ipairs(mix) do
  for _ = 1, m[1] do
    requests[#requests + 1] = wrk.format(m[2], m[3], m[5], m[4])
  end
end

local threads = {}
function setup(thread)
  threads[#threads + 1] = thread
end

function init(args)
  counter = 0
  statuses = {}
  bad = 0
  no_retry_after = 0
end

function request()
  counter = counter + 1
  return requests[(counter % #requests) + 1]
end

if delay_ms > 0 then
  function delay()
    return delay_ms
  end
end

function response(status, headers, body)
  local key = tostring(status)
  statuses[key] = (statuses[key] or 0) + 1
  if status >= 500 then
    local retry = headers["Retry-After"] or headers["retry-after"]
    if status ~= 503 or retry == nil then
      bad = bad + 1
    end
    if status == 503 and retry == nil then
      no_retry_after = no_retry_after + 1
    end
  end
end

function done(summary, latency, requests_stats)
  local total, bad_total, codes = 0, 0, {}
  for _, t in ipairs(threads) do
    local s = t:get("statuses")
    for k, v in pairs(s) do
      codes[k] = (codes[k] or 0) + v
      total = total + v
    end
    bad_total = bad_total + t:get("bad")
  end
  local keys = {}
  for k in pairs(codes) do keys[#keys + 1] = k end
  table.sort(keys)
  local parts = {}
  for _, k in ipairs(keys) do parts[#parts + 1] = k .. "=" .. codes[k] end
  io.write(string.format("RESULT requests=%d rps=%.1f p50_ms=%.3f p90_ms=%.3f p99_ms=%.3f max_ms=%.3f " ..
                         "socket_errors=%d timeouts=%d bad_5xx=%d statuses=%s\n",
    summary.requests, summary.requests / (summary.duration / 1e6), latency:percentile(50) / 1000,
    latency:percentile(90) / 1000, latency:percentile(99) / 1000, latency.max / 1000,
    summary.errors.connect + summary.errors.read + summary.errors.write, summary.errors.timeout,
    bad_total, table.concat(parts, ",")))
end
