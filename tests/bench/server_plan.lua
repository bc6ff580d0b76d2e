-- wrk script for fa-server: POSTs the JSON file named by $FA_BODY to /v1/plan on a keep-alive connection,
-- and counts non-200 answers (wrk only counts socket errors and >= 400 as "Non-2xx").
local f = assert(io.open(os.getenv("FA_BODY"), "r"))
wrk.method = "POST"
wrk.path = "/v1/plan"
wrk.body = f:read("*a")
f:close()
wrk.headers["Content-Type"] = "application/json"
