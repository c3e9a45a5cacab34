// iauv_common.ros._serialized_recording: the recorder's data path, in C++ on rcl.
//
// ChunkBuilder lays out the message records of one MCAP chunk and the chunk's message indexes (MCAP
// specification, "Message", "Message Index"): every message the stack's bags hold passes through it,
// whether the recorder took it or Python handed it over (iauv_tools.bags.writer.BagWriter.write).
//
// ChunkRecorder is the recorder's data path: a thread that waits on rcl subscriptions of serialized
// messages, takes each message (rcl_take_serialized_message), stamps it with its ROS clock and adds it
// to a ChunkBuilder; a chunk that holds more than the chunk size is finished and queued. On sim time
// the same thread takes /clock (as rclpy's TimeSource subscribes to it) and sets its clock from it, so
// that no message, /clock included, wakes Python. Python keeps everything else: which topics, with which QoS,
// the start-up handshake, and writing the finished chunks, the summary and metadata.yaml
// (iauv_tools.bags.recorder). No Python runs per message: that is what it saves (docs/architecture.md,
// "The recorder's CPU").

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <rcl/error_handling.h>
#include <rcl/node.h>
#include <rcl/subscription.h>
#include <rcl/time.h>
#include <rcl/wait.h>
#include <rosgraph_msgs/msg/clock.h>
#include <rmw/serialized_message.h>
#include <rosidl_runtime_c/message_type_support_struct.h>

#include <dlfcn.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <utility>
#include <vector>

namespace py = pybind11;

namespace {

constexpr uint8_t MESSAGE_OPCODE = 0x05;
// A message record's fields before its data: channel id u16, sequence u32, log time u64, publish time u64.
constexpr uint64_t MESSAGE_FIELDS_BYTES = 2 + 4 + 8 + 8;
constexpr int64_t WAIT_TIMEOUT_NS = 50'000'000;  // how soon a new subscription or stop() is noticed
constexpr char CLOCK_TOPIC[] = "/clock";

template <typename T>
void append_little_endian(std::string& out, T value) {
  for (size_t i = 0; i < sizeof(T); ++i) {
    out.push_back(static_cast<char>((static_cast<uint64_t>(value) >> (8 * i)) & 0xff));
  }
}

std::string rcl_failure(const std::string& what) {
  std::string message = what + ": " + rcl_get_error_string().str;
  rcl_reset_error();
  return message;
}

// Chunk buffers, kept for reuse: a fresh 1 MiB buffer is mapped by malloc and faulted in page by
// page, which cost as much as the rest of the writing (`scripts/iauv bench bags`).
class BufferPool {
 public:
  std::string get(size_t capacity) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) {
      std::string buffer;
      buffer.reserve(capacity);
      return buffer;
    }
    std::string buffer = std::move(free_.back());
    free_.pop_back();
    buffer.clear();
    return buffer;
  }

  void put(std::string&& buffer) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.size() < KEPT) {
      free_.push_back(std::move(buffer));
    }
  }

 private:
  static constexpr size_t KEPT = 8;  // chunks waiting to be written at most, in steady state
  std::mutex mutex_;
  std::vector<std::string> free_;
};

// A chunk's message records as Python sees them: a read-only buffer (no copy) whose memory goes back
// to the pool when Python lets it go.
class Records {
 public:
  Records(std::string&& bytes, std::shared_ptr<BufferPool> pool) : bytes_(std::move(bytes)), pool_(std::move(pool)) {}
  Records(const Records&) = delete;
  Records(Records&&) = default;
  ~Records() {
    if (pool_) {
      pool_->put(std::move(bytes_));
    }
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
  std::shared_ptr<BufferPool> pool_;
};

// The message records of one chunk, its message indexes and its counts.
struct Chunk {
  std::string records;
  uint64_t message_start_time = 0;  // [ns] the smallest log time
  uint64_t message_end_time = 0;    // [ns] the largest
  std::map<uint16_t, std::string> message_indexes;  // per channel: (log time, offset) u64 pairs
  std::map<uint16_t, uint64_t> counts;
};

class ChunkBuilder {
 public:
  explicit ChunkBuilder(size_t chunk_size)
      : chunk_size_(chunk_size), pool_(std::make_shared<BufferPool>()) {
    chunk_.records = pool_->get(capacity());
  }

  // Add a message record (sequence 0, publish time = log time, as the recorder has always written);
  // true once the chunk holds more than the chunk size, as mcap.Writer finishes its chunks.
  bool add(uint16_t channel, uint64_t log_time, const char* data, size_t size) {
    const uint64_t offset = chunk_.records.size();
    std::string& records = chunk_.records;
    records.push_back(static_cast<char>(MESSAGE_OPCODE));
    append_little_endian<uint64_t>(records, MESSAGE_FIELDS_BYTES + size);
    append_little_endian<uint16_t>(records, channel);
    append_little_endian<uint32_t>(records, 0);
    append_little_endian<uint64_t>(records, log_time);
    append_little_endian<uint64_t>(records, log_time);
    records.append(data, size);
    std::string& index = chunk_.message_indexes[channel];
    append_little_endian<uint64_t>(index, log_time);
    append_little_endian<uint64_t>(index, offset);
    if (chunk_.counts.empty()) {
      chunk_.message_start_time = chunk_.message_end_time = log_time;
    } else {
      chunk_.message_start_time = std::min(chunk_.message_start_time, log_time);
      chunk_.message_end_time = std::max(chunk_.message_end_time, log_time);
    }
    ++chunk_.counts[channel];
    return records.size() > chunk_size_;
  }

  bool empty() const { return chunk_.counts.empty(); }

  // The chunk so far; the builder starts a new one.
  Chunk take() {
    Chunk taken = std::move(chunk_);
    chunk_ = Chunk{};
    chunk_.records = pool_->get(capacity());
    return taken;
  }

  const std::shared_ptr<BufferPool>& pool() const { return pool_; }

 private:
  // A chunk ends with the message that takes it past the chunk size: room for one camera image more.
  size_t capacity() const { return 2 * chunk_size_; }

  size_t chunk_size_;
  std::shared_ptr<BufferPool> pool_;
  Chunk chunk_;
};

// (records, message start time, message end time, message indexes, counts), as Python takes a chunk.
py::tuple as_python(Chunk&& chunk, const std::shared_ptr<BufferPool>& pool) {
  py::dict indexes;
  for (const auto& [channel, index] : chunk.message_indexes) {
    indexes[py::int_(channel)] = py::bytes(index);
  }
  py::dict counts;
  for (const auto& [channel, count] : chunk.counts) {
    counts[py::int_(channel)] = py::int_(count);
  }
  py::object records = py::cast(Records(std::move(chunk.records), pool));
  return py::make_tuple(records, chunk.message_start_time, chunk.message_end_time, indexes, counts);
}

class PythonChunkBuilder {
 public:
  explicit PythonChunkBuilder(size_t chunk_size) : builder_(chunk_size) {}
  // data: the serialized message, any contiguous buffer (bytes, bytearray, memoryview).
  bool add(uint16_t channel, uint64_t log_time, const py::buffer& data) {
    const py::buffer_info buffer = data.request();
    if (buffer.ndim > 1 || (buffer.ndim == 1 && buffer.strides[0] != buffer.itemsize)) {
      throw std::invalid_argument("a message's data must be a contiguous buffer");
    }
    return builder_.add(channel, log_time, static_cast<const char*>(buffer.ptr),
                        static_cast<size_t>(buffer.size * buffer.itemsize));
  }
  py::object take() {
    return builder_.empty() ? py::object(py::none()) : py::object(as_python(builder_.take(), builder_.pool()));
  }

 private:
  ChunkBuilder builder_;
};

// The C type support of a message type (as sensor_msgs/msg/Image) from its package's
// rosidl_typesupport_c library at `library`, as rosbag2 loads it (rosbag2_cpp::get_typesupport_handle):
// without the type's Python message module, whose import (numpy included, which starts OpenBLAS's
// threads) cost the recorder 0.26 s of CPU for five of the bench source's types and OpenBLAS 0.1 s more
// (docs/architecture.md, "The recorder's data path"). The library stays loaded for the life of the process, as the subscriptions made with its type support need.
py::capsule message_type_support(const std::string& library, const std::string& msgtype) {
  const size_t first = msgtype.find('/');
  const size_t second = first == std::string::npos ? std::string::npos : msgtype.find('/', first + 1);
  if (second == std::string::npos || msgtype.find('/', second + 1) != std::string::npos) {
    throw std::invalid_argument("not a message type name (package/msg/Name): " + msgtype);
  }
  const std::string symbol = "rosidl_typesupport_c__get_message_type_support_handle__" + msgtype.substr(0, first) +
                             "__" + msgtype.substr(first + 1, second - first - 1) + "__" + msgtype.substr(second + 1);
  void* handle = dlopen(library.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    throw std::invalid_argument("cannot load the type support of " + msgtype + ": " + dlerror());
  }
  using Getter = const rosidl_message_type_support_t* (*)();
  const auto getter = reinterpret_cast<Getter>(dlsym(handle, symbol.c_str()));
  if (getter == nullptr) {
    throw std::invalid_argument("no type support for " + msgtype + " in " + library);
  }
  // Unnamed, as the _TYPE_SUPPORT capsules of rosidl's Python message classes, which rclpy takes.
  return py::capsule(static_cast<const void*>(getter()));
}

struct Subscription {
  uint16_t channel;
  rcl_subscription_t handle;
};

class ChunkRecorder {
 public:
  // context, node: the addresses of an rclpy node's rcl_context_t and rcl_node_t
  // (Node.context.handle.pointer, Node.handle.pointer), which must outlive stop(). clock_type_support:
  // None to stamp messages with the system time, or rosgraph_msgs/msg/Clock's type support capsule
  // (message_type_support, or the message class's _TYPE_SUPPORT)
  // to stamp them with the sim time of /clock (0 until the first /clock, as rclpy's clocks).
  ChunkRecorder(uintptr_t context, uintptr_t node, size_t chunk_size, const py::object& clock_type_support)
      : context_(reinterpret_cast<rcl_context_t*>(context)), node_(reinterpret_cast<rcl_node_t*>(node)), builder_(chunk_size) {
    if (!rcl_node_is_valid(node_)) {
      throw std::invalid_argument(rcl_failure("not a valid rcl node"));
    }
    rcl_allocator_t allocator = rcl_get_default_allocator();
    if (rcl_clock_init(RCL_ROS_TIME, &clock_, &allocator) != RCL_RET_OK) {
      throw std::runtime_error(rcl_failure("cannot make the recorder's clock"));
    }
    if (!clock_type_support.is_none()) {
      const auto* support = static_cast<const rosidl_message_type_support_t*>(clock_type_support.cast<py::capsule>().get_pointer());
      rcl_subscription_options_t options = rcl_subscription_get_default_options();
      options.qos.depth = 1;
      options.qos.reliability = RMW_QOS_POLICY_RELIABILITY_BEST_EFFORT;
      if (rcl_enable_ros_time_override(&clock_) != RCL_RET_OK ||
          rcl_subscription_init(&clock_subscription_, node_, support, CLOCK_TOPIC, &options) != RCL_RET_OK) {
        throw std::runtime_error(rcl_failure("cannot follow /clock"));
      }
      follows_clock_ = true;
    }
    thread_ = std::thread([this] { run(); });
  }

  ~ChunkRecorder() { stop(); }

  // Subscribe `channel` to `topic` with the message type's C type support (message_type_support, or
  // a message class's _TYPE_SUPPORT capsule) and a keep-last QoS of `depth`.
  void subscribe(uint16_t channel, const std::string& topic, const py::capsule& type_support, bool reliable,
                 bool transient_local, size_t depth) {
    auto subscription = std::make_unique<Subscription>();
    subscription->channel = channel;
    subscription->handle = rcl_get_zero_initialized_subscription();
    rcl_subscription_options_t options = rcl_subscription_get_default_options();
    options.qos.history = RMW_QOS_POLICY_HISTORY_KEEP_LAST;
    options.qos.depth = depth;
    options.qos.reliability = reliable ? RMW_QOS_POLICY_RELIABILITY_RELIABLE : RMW_QOS_POLICY_RELIABILITY_BEST_EFFORT;
    options.qos.durability = transient_local ? RMW_QOS_POLICY_DURABILITY_TRANSIENT_LOCAL : RMW_QOS_POLICY_DURABILITY_VOLATILE;
    const auto* support = static_cast<const rosidl_message_type_support_t*>(type_support.get_pointer());
    if (rcl_subscription_init(&subscription->handle, node_, support, topic.c_str(), &options) != RCL_RET_OK) {
      throw std::runtime_error(rcl_failure("cannot subscribe to " + topic));
    }
    std::lock_guard<std::mutex> lock(subscriptions_mutex_);
    subscriptions_.push_back(std::move(subscription));
  }

  size_t publisher_count(uint16_t channel) {
    std::lock_guard<std::mutex> lock(subscriptions_mutex_);
    for (const auto& subscription : subscriptions_) {
      if (subscription->channel == channel) {
        size_t count = 0;
        if (rcl_subscription_get_publisher_count(&subscription->handle, &count) != RCL_RET_OK) {
          throw std::runtime_error(rcl_failure("cannot count the publishers"));
        }
        return count;
      }
    }
    throw std::out_of_range("no subscription for channel " + std::to_string(channel));
  }

  // Finish the chunk in progress (if it holds a message), so that the next take_chunks returns it.
  void cut() {
    std::lock_guard<std::mutex> lock(chunks_mutex_);
    if (!builder_.empty()) {
      finished_.push_back(builder_.take());
    }
  }

  // The finished chunks, oldest first; raises if the thread failed.
  py::list take_chunks() {
    std::vector<Chunk> chunks;
    std::shared_ptr<BufferPool> pool;
    {
      std::lock_guard<std::mutex> lock(chunks_mutex_);
      if (!failure_.empty()) {
        throw std::runtime_error(failure_);
      }
      chunks.swap(finished_);
      pool = builder_.pool();
    }
    py::list taken;
    for (Chunk& chunk : chunks) {
      taken.append(as_python(std::move(chunk), pool));
    }
    return taken;
  }

  // Stop taking messages and drop the subscriptions (what was taken stays for take_chunks and cut).
  void stop() {
    if (!thread_.joinable()) {
      return;
    }
    running_ = false;
    {
      py::gil_scoped_release release;
      thread_.join();
    }
    std::lock_guard<std::mutex> lock(subscriptions_mutex_);
    bool finished = true;
    for (auto& subscription : subscriptions_) {
      finished = rcl_subscription_fini(&subscription->handle, node_) == RCL_RET_OK && finished;
    }
    subscriptions_.clear();
    if (follows_clock_) {
      finished = rcl_subscription_fini(&clock_subscription_, node_) == RCL_RET_OK && finished;
    }
    finished = rcl_clock_fini(&clock_) == RCL_RET_OK && finished;
    if (!finished) {
      rcl_reset_error();  // the process is ending its recording: nothing is left to report it to
    }
  }

 private:
  void run() {
    rcl_allocator_t allocator = rcl_get_default_allocator();
    rcl_wait_set_t wait_set = rcl_get_zero_initialized_wait_set();
    rcl_serialized_message_t message = rmw_get_zero_initialized_serialized_message();
    if (rmw_serialized_message_init(&message, 0, &allocator) != RMW_RET_OK ||
        rcl_wait_set_init(&wait_set, 0, 0, 0, 0, 0, 0, context_, allocator) != RCL_RET_OK) {
      fail(rcl_failure("cannot set up the recorder's wait"));
      return;
    }
    const bool follows_clock = follows_clock_;
    std::vector<Subscription*> waited;
    while (running_) {
      {
        std::lock_guard<std::mutex> lock(subscriptions_mutex_);
        if (waited.size() != subscriptions_.size()) {
          waited.clear();
          for (const auto& subscription : subscriptions_) {
            waited.push_back(subscription.get());
          }
          if (rcl_wait_set_resize(&wait_set, waited.size() + (follows_clock ? 1 : 0), 0, 0, 0, 0, 0) != RCL_RET_OK) {
            fail(rcl_failure("cannot resize the recorder's wait set"));
            break;
          }
        }
      }
      if (waited.empty()) {
        std::this_thread::sleep_for(std::chrono::nanoseconds(WAIT_TIMEOUT_NS));
        continue;
      }
      bool added = rcl_wait_set_clear(&wait_set) == RCL_RET_OK;
      if (follows_clock) {
        added = added && rcl_wait_set_add_subscription(&wait_set, &clock_subscription_, nullptr) == RCL_RET_OK;
      }
      for (Subscription* subscription : waited) {
        added = added && rcl_wait_set_add_subscription(&wait_set, &subscription->handle, nullptr) == RCL_RET_OK;
      }
      if (!added) {
        fail(rcl_failure("cannot fill the recorder's wait set"));
        break;
      }
      const rcl_ret_t waited_for = rcl_wait(&wait_set, WAIT_TIMEOUT_NS);
      if (waited_for == RCL_RET_TIMEOUT) {
        continue;
      }
      if (waited_for != RCL_RET_OK) {
        fail(rcl_failure("the recorder's wait failed"));
        break;
      }
      const size_t first = follows_clock ? 1 : 0;
      if (follows_clock && wait_set.subscriptions[0] != nullptr && !follow_clock()) {
        break;
      }
      for (size_t i = 0; i < waited.size(); ++i) {
        if (wait_set.subscriptions[first + i] != nullptr && !take_all(*waited[i], message)) {
          break;
        }
      }
    }
    if (rcl_wait_set_fini(&wait_set) != RCL_RET_OK || rmw_serialized_message_fini(&message) != RMW_RET_OK) {
      rcl_reset_error();  // at the end, nothing is left to report it to
    }
  }

  // Set the clock to the newest /clock; false (and the failure noted) if rcl fails.
  bool follow_clock() {
    rosgraph_msgs__msg__Clock clock_message{};
    rmw_message_info_t info = rmw_get_zero_initialized_message_info();
    bool taken = false;
    while (true) {
      const rcl_ret_t take = rcl_take(&clock_subscription_, &clock_message, &info, nullptr);
      if (take == RCL_RET_SUBSCRIPTION_TAKE_FAILED) {
        break;
      }
      if (take != RCL_RET_OK) {
        fail(rcl_failure("cannot take /clock"));
        return false;
      }
      taken = true;
    }
    const rcl_time_point_value_t now =
        RCUTILS_S_TO_NS(static_cast<int64_t>(clock_message.clock.sec)) + clock_message.clock.nanosec;
    if (taken && rcl_set_ros_time_override(&clock_, now) != RCL_RET_OK) {
      fail(rcl_failure("cannot set the clock"));
      return false;
    }
    return true;
  }

  // Take every message the subscription holds; false (and the failure noted) if rcl fails.
  bool take_all(Subscription& subscription, rcl_serialized_message_t& message) {
    while (true) {
      rmw_message_info_t info = rmw_get_zero_initialized_message_info();
      const rcl_ret_t taken = rcl_take_serialized_message(&subscription.handle, &message, &info, nullptr);
      if (taken == RCL_RET_SUBSCRIPTION_TAKE_FAILED) {
        return true;
      }
      if (taken != RCL_RET_OK) {
        fail(rcl_failure("cannot take a message"));
        return false;
      }
      rcl_time_point_value_t now = 0;
      if (rcl_clock_get_now(&clock_, &now) != RCL_RET_OK) {
        fail(rcl_failure("cannot read the clock"));
        return false;
      }
      std::lock_guard<std::mutex> lock(chunks_mutex_);
      if (builder_.add(subscription.channel, static_cast<uint64_t>(now), reinterpret_cast<const char*>(message.buffer),
                       message.buffer_length)) {
        finished_.push_back(builder_.take());
      }
    }
  }

  void fail(const std::string& why) {
    std::lock_guard<std::mutex> lock(chunks_mutex_);
    failure_ = why;
    running_ = false;
  }

  rcl_context_t* context_;
  rcl_node_t* node_;
  rcl_clock_t clock_{};
  rcl_subscription_t clock_subscription_ = rcl_get_zero_initialized_subscription();
  bool follows_clock_ = false;
  std::mutex subscriptions_mutex_;
  std::vector<std::unique_ptr<Subscription>> subscriptions_;
  std::mutex chunks_mutex_;
  ChunkBuilder builder_;
  std::vector<Chunk> finished_;
  std::string failure_;
  std::atomic<bool> running_{true};
  std::thread thread_;
};

}  // namespace

PYBIND11_MODULE(_serialized_recording, module) {
  module.doc() = "The recorder's data path on rcl, and the MCAP chunk layout every bag of the stack is written with.";
  module.def("message_type_support", &message_type_support, py::arg("library"), py::arg("msgtype"),
             "The C type support (a capsule) of a message type name, from its rosidl_typesupport_c library.");
  py::class_<Records>(module, "Records", py::buffer_protocol())
      .def_buffer([](Records& records) {
        const std::string& bytes = records.bytes();
        return py::buffer_info(const_cast<char*>(bytes.data()), 1, py::format_descriptor<uint8_t>::format(), 1,
                               {static_cast<py::ssize_t>(bytes.size())}, {1}, /*readonly=*/true);
      })
      .def("__len__", [](const Records& records) { return records.bytes().size(); });
  py::class_<PythonChunkBuilder>(module, "ChunkBuilder")
      .def(py::init<size_t>(), py::arg("chunk_size"))
      .def("add", &PythonChunkBuilder::add, py::arg("channel"), py::arg("log_time"), py::arg("data"),
           "Add a message record; True once the chunk holds more than chunk_size bytes.")
      .def("take", &PythonChunkBuilder::take,
           "The chunk so far as (records, message start time, message end time, message indexes, counts), "
           "or None if it holds no message; a new chunk begins.");
  py::class_<ChunkRecorder>(module, "ChunkRecorder")
      .def(py::init<uintptr_t, uintptr_t, size_t, const py::object&>(), py::arg("context"), py::arg("node"),
           py::arg("chunk_size"), py::arg("clock_type_support"))
      .def("subscribe", &ChunkRecorder::subscribe, py::arg("channel"), py::arg("topic"), py::arg("type_support"),
           py::arg("reliable"), py::arg("transient_local"), py::arg("depth"))
      .def("publisher_count", &ChunkRecorder::publisher_count, py::arg("channel"))
      .def("cut", &ChunkRecorder::cut)
      .def("take_chunks", &ChunkRecorder::take_chunks)
      .def("stop", &ChunkRecorder::stop);
}
