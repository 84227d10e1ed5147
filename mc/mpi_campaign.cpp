#include "mc/mpi_campaign.hpp"

#include "engine/demand.hpp"

// The C API only (Open MPI and MPICH would otherwise pull in their deprecated C++ bindings).
#define OMPI_SKIP_MPICXX 1
#define MPICH_SKIP_MPICXX 1
#include <mpi.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstring>
#include <deque>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <thread>

#include "process/files.hpp"

namespace marsadcs {

namespace {

using Clock = std::chrono::steady_clock;

constexpr int kTagRows = 1;   // rank > 0 -> 0: the rows of its last chunk (none at first), asking for more
constexpr int kTagChunk = 2;  // 0 -> rank: int64 first, last of its next chunk (last < first: no more)
constexpr int kTagFail = 3;   // rank > 0 -> 0: why it cannot go on (text)
constexpr int kTagWant = 4;   // rank > 0 -> 0: int64 worst run it wrote (-1: none yet), double its seconds; asking for one
constexpr int kTagJob = 5;    // 0 -> rank: int64 worst run to write (-1: no more), then its folder (text)
constexpr int kTagAlive = 6;  // rank > 0 -> 0: still writing its worst run (empty)
constexpr double kRootSilenceSeconds = 60.0;  // a rank's longest wait for rank 0 (busy with one run at most)

// One row on the wire, fixed size for a campaign (native byte order: the ranks of a job run one
// binary on one kind of machine):
//   0  int64   run
//   8  uint64  key
//  16  uint8   status; uint8 pass; uint16 0; uint32 error length
//  24  uint64  defined-metrics mask (bit m)
//  32  double  metric value [metric_count()] (0 when not defined)
//  ..  double  drawn value [columns]
//  ..  uint8   requirement met [requirements]
// A chunk's message is int64 first, int64 last, its rows in run order, then the error texts of
// its rows that did not end ok, one after the other.
struct RowLayout {
  std::size_t columns = 0, requirements = 0;
  static std::size_t header() { return 32 + 8 * std::size_t(metric_count()); }
  std::size_t bytes() const { return header() + 8 * columns + requirements; }
};

template <typename T>
void put(std::vector<char>& buf, std::size_t at, const T& v) {
  std::memcpy(buf.data() + at, &v, sizeof v);
}
template <typename T>
T get(const std::vector<char>& buf, std::size_t at) {
  T v;
  std::memcpy(&v, buf.data() + at, sizeof v);
  return v;
}

std::vector<char> chunk_header(long first, long last) {
  std::vector<char> buf(16);
  put(buf, 0, std::int64_t(first));
  put(buf, 8, std::int64_t(last));
  return buf;
}

// Appends r's fixed part at the end of buf (error texts are appended after every row).
void pack_row(std::vector<char>& buf, const RowLayout& L, const RunRow& r) {
  const std::size_t at = buf.size();
  buf.resize(at + L.bytes(), 0);
  put(buf, at, std::int64_t(r.run));
  put(buf, at + 8, r.key);
  std::uint64_t mask = 0;
  for (std::size_t m = 0; m < r.metrics.value.size(); ++m)
    if (r.metrics.value[m]) {
      mask |= std::uint64_t(1) << m;
      put(buf, at + 32 + 8 * m, *r.metrics.value[m]);
    }
  put(buf, at + 16, std::uint8_t(r.metrics.status));
  put(buf, at + 17, std::uint8_t(r.pass));
  put(buf, at + 20, std::uint32_t(r.metrics.error.size()));
  put(buf, at + 24, mask);
  for (std::size_t k = 0; k < L.columns; ++k) put(buf, at + RowLayout::header() + 8 * k, r.values[k]);
  for (std::size_t k = 0; k < L.requirements; ++k)
    put(buf, at + RowLayout::header() + 8 * L.columns + k, std::uint8_t(r.req[k]));
}

// The rows of a chunk message into rows[run - first_run]; how many.
long unpack_rows(const std::vector<char>& buf, const RowLayout& L, std::vector<RunRow>& rows, long first_run) {
  const long first = long(get<std::int64_t>(buf, 0)), last = long(get<std::int64_t>(buf, 8));
  const long n = std::max(0L, last - first + 1);
  std::size_t text = 16 + std::size_t(n) * L.bytes();
  if (buf.size() < text) throw std::runtime_error("a chunk message is cut short");
  for (long i = 0; i < n; ++i) {
    const std::size_t at = 16 + std::size_t(i) * L.bytes();
    RunRow r;
    r.run = long(get<std::int64_t>(buf, at));
    r.key = get<std::uint64_t>(buf, at + 8);
    r.metrics.status = RunStatus(get<std::uint8_t>(buf, at + 16));
    r.pass = get<std::uint8_t>(buf, at + 17) != 0;
    const auto error_len = get<std::uint32_t>(buf, at + 20);
    const auto mask = get<std::uint64_t>(buf, at + 24);
    for (std::size_t m = 0; m < r.metrics.value.size(); ++m)
      if (mask & (std::uint64_t(1) << m)) r.metrics.value[m] = get<double>(buf, at + 32 + 8 * m);
    for (std::size_t k = 0; k < L.columns; ++k) r.values.push_back(get<double>(buf, at + RowLayout::header() + 8 * k));
    for (std::size_t k = 0; k < L.requirements; ++k)
      r.req.push_back(get<std::uint8_t>(buf, at + RowLayout::header() + 8 * L.columns + k) != 0);
    if (text + error_len > buf.size()) throw std::runtime_error("a chunk message is cut short");
    r.metrics.error.assign(buf.data() + text, error_len);
    text += error_len;
    rows[std::size_t(r.run - first_run)] = std::move(r);
  }
  return n;
}

RowLayout layout_of(const RunBatch& b) {
  MARSADCS_DEMAND(metric_count() <= 64, "the row layout's metric mask holds 64 metrics");
  return {b.campaign->columns().size(), b.campaign->requirements.size()};
}

// Why a rank was stopped, after "interrupted by SIGNAL while ...": SIGINT is a Ctrl-C; SIGTERM
// is what mpirun sends every rank both on a Ctrl-C and when a rank exited early.
std::string interrupt_cause(const Interrupted& e) {
  return e.signal == SIGINT ? " (interrupted: Ctrl-C)"
                            : " (interrupted: a Ctrl-C, or mpirun stopping the job because a rank exited early; then "
                              "its report names the rank)";
}

std::string runs_text(long first, long last) {
  return first == last ? "run " + std::to_string(first) : "runs " + std::to_string(first) + "-" + std::to_string(last);
}

// A message that has arrived, received.
struct Message {
  int source = 0, tag = 0;
  std::vector<char> bytes;
};

// The next message that is already there from source with tag (MPI_ANY_SOURCE / MPI_ANY_TAG:
// any), or nothing.
std::optional<Message> poll_message(int source = MPI_ANY_SOURCE, int tag = MPI_ANY_TAG) {
  int flag = 0;
  MPI_Status st;
  if (MPI_Iprobe(source, tag, MPI_COMM_WORLD, &flag, &st) != MPI_SUCCESS || !flag) return std::nullopt;
  int bytes = 0;
  MPI_Get_count(&st, MPI_BYTE, &bytes);
  Message m{st.MPI_SOURCE, st.MPI_TAG, std::vector<char>(std::size_t(std::max(0, bytes)))};
  MPI_Recv(m.bytes.data(), bytes, MPI_BYTE, st.MPI_SOURCE, st.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
  return m;
}

// Waits for n requests, at most seconds (checking the stop flag); false on time-out.
bool wait_bounded(MPI_Request* rq, int n, double seconds) {
  const auto t0 = Clock::now();
  for (;;) {
    int flag = 0;
    MPI_Testall(n, rq, &flag, MPI_STATUSES_IGNORE);
    if (flag) return true;
    throw_if_stopped();
    if (seconds_since(t0) > seconds) return false;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}

void send_bytes(const std::vector<char>& buf, int tag) {
  MPI_Request rq;
  MPI_Isend(buf.data(), int(buf.size()), MPI_BYTE, 0, tag, MPI_COMM_WORLD, &rq);
  if (!wait_bounded(&rq, 1, kRootSilenceSeconds))
    throw std::runtime_error("rank 0 took nothing for " + std::to_string(int(kRootSilenceSeconds)) + " s");
}

// The envelope reductions, bounded: counts add, maxima take the larger (every rank has the same
// envelopes, in the same order).
bool reduce_envelopes(Envelopes& envs, int rank, double seconds) {
  std::vector<MPI_Request> rq;
  for (Envelope* env : envs.all()) {
    auto counts = env->counts_data();
    auto maxima = env->max_data();
    rq.resize(rq.size() + 2);
    MPI_Ireduce(rank == 0 ? MPI_IN_PLACE : counts.data(), counts.data(), int(counts.size()), MPI_UINT64_T, MPI_SUM, 0,
                MPI_COMM_WORLD, &rq[rq.size() - 2]);
    MPI_Ireduce(rank == 0 ? MPI_IN_PLACE : maxima.data(), maxima.data(), int(maxima.size()), MPI_DOUBLE, MPI_MAX, 0,
                MPI_COMM_WORLD, &rq[rq.size() - 1]);
  }
  return wait_bounded(rq.data(), int(rq.size()), seconds);
}

// The fault a test build injects (set_mpi_fault_hook): none unless a hook is set.
MpiFault (*g_fault_hook)(int rank) = nullptr;
MpiFault fault_of(int rank) { return g_fault_hook ? g_fault_hook(rank) : MpiFault{}; }

// A rank > 0 whose work failed: tells rank 0 (which says it in one line and ends the job), then
// waits for that, bounded; the caller rethrows.
void tell_root_failed(const std::string& text) {
  send_bytes(std::vector<char>(text.begin(), text.end()), kTagFail);
  std::this_thread::sleep_for(std::chrono::seconds(int(MpiCampaign::kSilenceSeconds)));
}

// The next message from source with tag, waiting at most seconds.
std::vector<char> recv_bounded(int source, int tag, double seconds) {
  const auto t0 = Clock::now();
  for (;;) {
    if (std::optional<Message> m = poll_message(source, tag)) return std::move(m->bytes);
    throw_if_stopped();
    if (seconds_since(t0) > seconds)
      throw std::runtime_error("rank 0 sent nothing for " + std::to_string(int(seconds)) + " s");
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
}
}  // namespace

void set_mpi_fault_hook(MpiFault (*hook)(int rank)) { g_fault_hook = hook; }

MpiCampaign::MpiCampaign() {
  MPI_Init(nullptr, nullptr);
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiCampaign::~MpiCampaign() {
  if (finalize_) MPI_Finalize();
}

std::string MpiCampaign::share(const std::string& text) {
  std::int64_t size = rank_ == 0 ? std::int64_t(text.size()) : 0;
  MPI_Request rq;
  MPI_Ibcast(&size, 1, MPI_INT64_T, 0, MPI_COMM_WORLD, &rq);
  const std::string late = "rank 0 sent no campaign plan within " + std::to_string(int(kRootSilenceSeconds)) + " s";
  if (!wait_bounded(&rq, 1, kRootSilenceSeconds)) {
    finalize_ = false;
    throw std::runtime_error(late);
  }
  std::string out = rank_ == 0 ? text : std::string(std::size_t(size), '\0');
  MPI_Ibcast(out.data(), int(size), MPI_BYTE, 0, MPI_COMM_WORLD, &rq);
  if (!wait_bounded(&rq, 1, kRootSilenceSeconds)) {
    finalize_ = false;
    throw std::runtime_error(late);
  }
  return out;
}

bool MpiCampaign::agree(const std::exception_ptr& error) {
  int mine = error ? rank_ : size_, first = size_;
  MPI_Request rq;
  MPI_Iallreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD, &rq);
  if (!wait_bounded(&rq, 1, kRootSilenceSeconds)) {
    finalize_ = false;
    throw std::runtime_error("the ranks did not all start within " + std::to_string(int(kRootSilenceSeconds)) + " s");
  }
  if (rank_ != 0) return first == size_;
  if (error) std::rethrow_exception(error);
  if (first < size_)
    throw InputError("rank " + std::to_string(first) + " could not set up the campaign rank 0 sent (is the control-law "
                     "plug-in, if any, on a file system every node sees?)");
  return true;
}

BatchResult MpiCampaign::stats(const RunBatch& b, const RunsProgress& progress) {
  const long n = b.last - b.first + 1;
  const RowLayout L = layout_of(b);
  BatchResult out;
  out.rows.resize(std::size_t(std::max(0L, n)));
  Envelopes env = campaign_envelopes(b);
  // Chunks: about 8 per rank (dynamic: a slow rank takes fewer), at most 256 runs.
  // Guided chunks: a rank asking gets 1/(4 P) of the runs left, at most 256 (so rows flow back
  // steadily) and at least 1: large while much is left, single runs at the end, so no rank
  // idles for long while another finishes a big last chunk.
  const long chunk = std::clamp(n / (4L * size_), 1L, 256L);  // the largest chunk
  struct Held {
    long first = 1, last = 0;  // its chunk (none when last < first)
    Clock::time_point since = Clock::now();
    bool finished = false;     // told there is no more work
  };
  std::vector<Held> held(static_cast<std::size_t>(size_));
  held[0].finished = true;
  int active = size_ - 1;
  long next = b.first, done = 0, own = 0;
  auto chunk_now = [&] { return std::clamp((b.last - next + 1) / (4L * size_), 1L, chunk); };
  double own_seconds = 0.0;
  finalize_ = false;  // from here until the reduction, a failure leaves without MPI_Finalize
  auto hand_out = [&](int r) {
    Held& h = held[std::size_t(r)];
    h.since = Clock::now();
    if (next <= b.last) {
      h.first = next;
      h.last = std::min(b.last, next + chunk_now() - 1);
      next = h.last + 1;
    } else {
      h.first = 1;
      h.last = 0;
      h.finished = true;
      --active;
    }
    const std::vector<char> a = chunk_header(h.first, h.last);
    MPI_Send(a.data(), int(a.size()), MPI_BYTE, r, kTagChunk, MPI_COMM_WORLD);  // 16 bytes: sent eagerly, never blocks
  };
  auto holders = [&] {
    std::string s;
    for (int r = 1; r < size_; ++r)
      if (const Held& h = held[std::size_t(r)]; !h.finished && h.last >= h.first)
        s += (s.empty() ? "" : ", ") + ("rank " + std::to_string(r) + " held " + runs_text(h.first, h.last));
    return s.empty() ? std::string("no rank held runs") : s;
  };
  Trajectory buffer;
  auto last_progress = Clock::now();
  try {
    while (active > 0 || next <= b.last) {
      throw_if_stopped();
      while (const std::optional<Message> m = poll_message()) {
        const Held& h = held[std::size_t(m->source)];
        if (m->tag == kTagFail)
          throw std::runtime_error("rank " + std::to_string(m->source) + " failed in its " + runs_text(h.first, h.last) +
                                   ": " + std::string(m->bytes.begin(), m->bytes.end()));
        done += unpack_rows(m->bytes, L, out.rows, b.first);
        hand_out(m->source);
      }
      // A rank is lost when it is silent far longer than its chunk takes at rank 0's pace.
      const double limit = kSilenceSeconds + 20.0 * double(chunk) * (own ? own_seconds / double(own) : 0.0);
      for (int r = 1; r < size_; ++r)
        if (const Held& h = held[std::size_t(r)]; !h.finished && seconds_since(h.since) > limit)
          throw std::runtime_error("rank " + std::to_string(r) + " sent nothing for " + std::to_string(int(limit)) +
                                   " s while it held " + (h.last >= h.first ? runs_text(h.first, h.last) : "no runs") +
                                   ": it is hung or dead");
      if (next <= b.last) {  // rank 0 computes too, one run between looks at the mailbox
        const auto t0 = Clock::now();
        const long i = next++;
        out.rows[std::size_t(i - b.first)] = run_one(*b.campaign, b.kase, b.seed, i, buffer, &env);
        own_seconds += seconds_since(t0);
        ++own;
        ++done;
      } else {
        std::this_thread::sleep_for(std::chrono::microseconds(200));
      }
      if (progress && Clock::now() - last_progress > std::chrono::milliseconds(500)) {
        last_progress = Clock::now();
        progress(done, n);
      }
    }
    const auto t_reduce = Clock::now();
    if (!reduce_envelopes(env, 0, kSilenceSeconds))
      throw std::runtime_error("the envelope reduction did not end within " + std::to_string(int(kSilenceSeconds)) + " s");
    reduce_seconds_ = seconds_since(t_reduce);
  } catch (const Interrupted& e) {
    throw std::runtime_error(std::string(e.what()) + " while " + holders() + interrupt_cause(e));
  }
  finalize_ = true;
  if (progress) progress(n, n);
  out.envelopes = std::move(env);
  return out;
}

void MpiCampaign::work(const RunBatch& b) {
  const RowLayout L = layout_of(b);
  Envelopes env = campaign_envelopes(b);
  const MpiFault fault = fault_of(rank_);
  long ran = 0;
  Trajectory buffer;
  std::vector<char> msg = chunk_header(1, 0);
  finalize_ = false;
  for (;;) {
    send_bytes(msg, kTagRows);
    const std::vector<char> reply = recv_bounded(0, kTagChunk, kRootSilenceSeconds);
    if (reply.size() != 16) throw std::runtime_error("a chunk message from rank 0 has the wrong size");
    const std::int64_t a[2] = {get<std::int64_t>(reply, 0), get<std::int64_t>(reply, 8)};
    if (a[1] < a[0]) break;
    msg = chunk_header(long(a[0]), long(a[1]));
    std::string errors;
    for (long i = long(a[0]); i <= long(a[1]); ++i) {
      if (ran == fault.after && fault.how == MpiFault::How::exit) ::_exit(3);
      RunRow r;
      try {
        if (ran == fault.after && fault.how == MpiFault::How::throw_run) throw std::runtime_error("test fault");
        r = run_one(*b.campaign, b.kase, b.seed, i, buffer, &env);
      } catch (const Interrupted&) {
        throw;
      } catch (const std::exception& e) {
        tell_root_failed("run " + std::to_string(i) + ": " + e.what());
        throw;
      }
      pack_row(msg, L, r);
      errors += r.metrics.error;
      ++ran;
    }
    msg.insert(msg.end(), errors.begin(), errors.end());
  }
  if (!reduce_envelopes(env, rank_, kRootSilenceSeconds))
    throw std::runtime_error("rank 0 did not take the envelope within " + std::to_string(int(kRootSilenceSeconds)) + " s");
  finalize_ = true;
}

CampaignRendersDone MpiCampaign::renders(const McPlan& plan, std::vector<Task> local, const std::vector<WorstJob>& jobs,
                                         const RunProgress& say) {
  struct Held {
    long run = -1;             // the worst run it writes (-1: none)
    Clock::time_point since = Clock::now();
    bool finished = false;     // told there is no more
  };
  std::vector<Held> held(static_cast<std::size_t>(size_));
  held[0].finished = true;
  int active = size_ - 1;
  std::deque<WorstJob> queue(jobs.begin(), jobs.end());  // worst first
  std::vector<StageTime> stages;
  std::map<std::string, std::string> outputs;  // of rank 0's own tasks, by name
  const int total = int(local.size() + jobs.size());
  std::vector<std::string> own_running;
  int own_done = 0;  // rank 0's tasks finished (their stages are added at the end)
  auto report = [&] {
    if (!say) return;
    std::vector<std::string> running = own_running;  // rank 0's own ("worst run 18 on rank 0")
    for (int r = 1; r < size_; ++r)
      if (held[std::size_t(r)].run >= 0)
        running.push_back("worst run " + std::to_string(held[std::size_t(r)].run) + " on rank " + std::to_string(r));
    say(renders_progress_text(int(stages.size()) + own_done, total, running));
  };
  auto hand_out = [&](int r) {
    Held& h = held[std::size_t(r)];
    std::vector<char> msg(8);
    if (queue.empty()) {
      put(msg, 0, std::int64_t(-1));
      h.run = -1;
      h.finished = true;
      --active;
    } else {
      put(msg, 0, std::int64_t(queue.front().run));
      // Absolute: a rank on another node may have started in another working folder.
      const std::string dir = std::filesystem::absolute(queue.front().dir).string();
      msg.insert(msg.end(), dir.begin(), dir.end());
      h.run = queue.front().run;
      queue.pop_front();
    }
    MPI_Send(msg.data(), int(msg.size()), MPI_BYTE, r, kTagJob, MPI_COMM_WORLD);  // a path: sent eagerly
    report();
  };
  // Answers every rank that asked or said it is alive; throws for a failed or silent rank.
  auto serve = [&] {
    while (const std::optional<Message> m = poll_message()) {
      const int r = m->source;
      const std::vector<char>& msg = m->bytes;
      Held& h = held[std::size_t(r)];
      h.since = Clock::now();
      if (m->tag == kTagFail)
        throw std::runtime_error("rank " + std::to_string(r) + " failed writing " + std::string(msg.begin(), msg.end()));  // "worst run N: why"
      if (m->tag != kTagWant) continue;
      if (msg.size() != 16) throw std::runtime_error("a request from rank " + std::to_string(r) + " has the wrong size");
      if (const auto run = get<std::int64_t>(msg, 0); run >= 0)
        stages.push_back({"worst run " + std::to_string(run) + " on rank " + std::to_string(r), get<double>(msg, 8)});
      hand_out(r);
    }
    for (int r = 1; r < size_; ++r)
      if (const Held& h = held[std::size_t(r)]; !h.finished && seconds_since(h.since) > kSilenceSeconds)
        throw std::runtime_error("rank " + std::to_string(r) + " sent nothing for " + std::to_string(int(kSilenceSeconds)) +
                                 " s while " + (h.run >= 0 ? "it wrote worst run " + std::to_string(h.run) : "rank 0 waited for it") +
                                 ": it is hung or dead");
  };
  // Rank 0's own children: the local tasks first, then worst runs from the queue the ranks
  // take from (the ranks that asked are answered first).
  std::size_t next_local = 0;
  const TaskSource source = [&]() -> std::optional<Task> {
    serve();
    if (next_local < local.size()) return std::move(local[next_local++]);
    if (queue.empty()) return std::nullopt;
    Task t = worst_task(plan, queue.front());
    t.name += " on rank 0";
    queue.pop_front();
    return t;
  };
  finalize_ = false;  // ranks wait for work: a failure leaves without MPI_Finalize
  try {
    const auto own = run_tasks(source, size_ == 1 ? std::max(1, plan.jobs) : 1, total,
                               [&](int n, int, const std::vector<std::string>& running) {
                                 own_done = n;
                                 own_running = running;
                                 report();
                               },
                               serve);
    for (const TaskResult& r : own) {
      stages.push_back({r.name, r.seconds});
      outputs[r.name] = r.output;
    }
    own_done = 0;
    own_running.clear();
    while (active > 0) {
      throw_if_stopped();
      serve();
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
  } catch (const Interrupted& e) {
    // Say which ranks were writing worst runs.
    std::string writing;
    for (int r = 1; r < size_; ++r)
      if (held[std::size_t(r)].run >= 0)
        writing += (writing.empty() ? "" : ", ") + ("rank " + std::to_string(r) + " wrote worst run " +
                                                    std::to_string(held[std::size_t(r)].run));
    throw std::runtime_error(std::string(e.what()) + " while " + (writing.empty() ? "no rank wrote a worst run" : writing) +
                             interrupt_cause(e));
  }
  finalize_ = true;
  return {std::move(stages), std::move(outputs)};
}

void MpiCampaign::render_jobs(const McPlan& plan) {
  const MpiFault fault = fault_of(rank_);
  std::int64_t done_run = -1;
  double done_seconds = 0.0;
  finalize_ = false;
  for (;;) {
    std::vector<char> want(16);
    put(want, 0, done_run);
    put(want, 8, done_seconds);
    send_bytes(want, kTagWant);
    const std::vector<char> msg = recv_bounded(0, kTagJob, kRootSilenceSeconds);
    if (msg.size() < 8) throw std::runtime_error("a worst-run message from rank 0 is cut short");
    const WorstJob job{long(get<std::int64_t>(msg, 0)), std::string(msg.begin() + 8, msg.end())};
    if (job.run < 0) break;
    const auto t0 = Clock::now();
    auto alive = Clock::now();
    try {
      if (fault.after >= 0 && fault.how == MpiFault::How::throw_render)  // as the pool says a failed task: "NAME: why"
        throw std::runtime_error("worst run " + std::to_string(job.run) + ": test fault");
      bool taken = false;
      run_tasks([&]() -> std::optional<Task> {
                  if (taken) return std::nullopt;
                  taken = true;
                  return worst_task(plan, job);
                },
                1, 1, nullptr,
                [&] {
                  if (seconds_since(alive) < kAliveSeconds) return;
                  alive = Clock::now();
                  send_bytes({}, kTagAlive);
                });
    } catch (const Interrupted&) {
      throw;
    } catch (const std::exception& e) {
      tell_root_failed(e.what());
      throw;
    }
    done_run = job.run;
    done_seconds = seconds_since(t0);
  }
  finalize_ = true;
}

}  // namespace marsadcs
