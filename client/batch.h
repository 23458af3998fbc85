#pragma once
/// @file batch.h
/// `remesh-client batch`: a collection of mesh files, one job each, spread over one or more
/// servers with N jobs in flight, retried on another replica when a replica goes away, written
/// atomically, and recorded in a manifest (OUT_DIR/manifest.jsonl) that makes a rerun resume.
///
/// Targets: one address ("host:port"), a DNS name that resolves to several replicas (one
/// channel, gRPC's round_robin over its addresses: "dns:///remesh-headless:50051"), or a comma
/// list ("h1:p1,h2:p2": one channel per replica; attempt k of a job goes to the next replica
/// after the one attempt k-1 used, skipping replicas that failed in the last seconds).
///
/// Retried (at most `attempts` attempts, backoff 100 ms doubling to 2 s): UNAVAILABLE
/// (replica down, draining, stream broken), ABORTED, UNKNOWN, DATA_LOSS (result cut short),
/// CANCELLED when the batch did not cancel it, RESOURCE_EXHAUSTED with a retry-after
/// (full queue). Every other code is the server's verdict on the input ("refused") and is
/// final.
///
/// Manifest: JSON Lines, one object appended and fsync'd when a job ends; the latest line per
/// input wins: {"input", "output", "status": "ok"|"refused"|"failed", "code", "message",
/// "attempts", "replica", "seconds", "job" (a fingerprint of the job's options), "summary"}.
/// A rerun skips an input whose latest record is "ok" with its output present, or "refused",
/// for the same job fingerprint; it redoes everything else.

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "client/remesh_client.h"

namespace remesh::client {

/// One file of the batch: where it is read from and where its result goes.
struct BatchItem {
  std::string input;   ///< path of the input mesh
  std::string output;  ///< path of the result
};

/// The inputs of `in` and their outputs in `out_dir`. `in` is a directory (every mesh file
/// below it, sorted, subdirectories kept in the output) or a list file (one path per line,
/// relative to the list's directory; blank lines and '#' comments skipped; outputs by file
/// name). `output_ext` ("obj", "drc", ...; "" = the input's own, .gltf -> .glb) sets the
/// outputs' extension.
/// @throws InvalidInput when `in` does not exist, has no mesh file, or two inputs map to one
/// output.
std::vector<BatchItem> batch_items(const std::string& in, const std::string& out_dir,
                                   const std::string& output_ext);

/// How a batch runs. `job` is the template of every job (its mesh, formats and tag are set per
/// file); `client` the connection settings (its `server` and `retries` are not used).
struct BatchOptions {
  std::string target = "127.0.0.1:50051";
  int jobs = 4;        ///< jobs in flight
  int attempts = 4;    ///< attempts per job, in all
  Job job;
  ClientOptions client;
  bool progress = false;  ///< a live line on stderr (only when it is a terminal)
};

/// One manifest record.
struct BatchRecord {
  std::string input, output;
  std::string status;  ///< "ok", "refused", "failed"; "skipped-ok"/"skipped-refused" on resume
  std::string code;    ///< "OK" or the gRPC code name
  std::string message;
  int attempts = 0;
  std::string replica;
  double seconds = 0;
  std::string summary_json = "{}";  ///< the summary metrics (ok jobs)
};

/// What a batch did: one record per item, in the items' order.
struct BatchReport {
  std::vector<BatchRecord> records;
  int ok = 0, refused = 0, failed = 0, skipped = 0;  ///< skipped = done before (resumed)
  double seconds = 0;
  bool all_ok() const;  ///< every item ok now (skipped ones by their earlier record)
};

/// Runs the batch into `out_dir` (created if missing), resuming from its manifest.
/// @throws InvalidInput on bad options; RemeshError/runtime_error only for the manifest itself.
BatchReport run_batch(const std::vector<BatchItem>& items, const std::string& out_dir,
                      const BatchOptions& options);

/// The fingerprint of a job template as the manifest records it (16 hex digits).
std::string job_fingerprint(const Job& job);

}  // namespace remesh::client
