// ROS 2 bags in sqlite3 storage (rosbag2's storage before Iron, still Humble's default) through
// Debian's libsqlite3. Every rosbag2 schema has the two tables read here:
//   topics(id, name, type, serialization_format, ...)  messages(id, topic_id, timestamp, data)
// (later schemas add offered_qos_profiles, type_description_hash and the schema / metadata /
// message_definitions tables, which are not needed). The database is opened read-only; SQLite
// checks its own pages, and a corrupt database fails with its message.

#include <sqlite3.h>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <set>
#include <string>

#include "ros2_bag.h"

namespace slipnav::perception::internal {
namespace {

// "file:" URI of a path: the characters a URI gives meaning to are escaped.
std::string FileUri(const std::string& path) {
  std::string uri = "file:";
  for (const char c : path) {
    if (c == '%' || c == '?' || c == '#') {
      char hex[4];
      std::snprintf(hex, sizeof hex, "%%%02X", static_cast<unsigned char>(c));
      uri += hex;
    } else {
      uri += c;
    }
  }
  return uri;
}

std::uint64_t AsTime(sqlite3_int64 t) { return t < 0 ? 0 : static_cast<std::uint64_t>(t); }

class SqliteStorage : public Ros2Storage {
 public:
  explicit SqliteStorage(const std::string& path) : path_(path) {
    sqlite3* db = nullptr;
    // Read-only, and immutable when the folder cannot hold SQLite's lock files (a bag on a
    // read-only mount): the bag is never written either way.
    int rc = sqlite3_open_v2((FileUri(path) + "?mode=ro").c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI, nullptr);
    db_.reset(db);
    if (rc == SQLITE_OK) rc = Probe();
    if (rc == SQLITE_CANTOPEN || rc == SQLITE_READONLY) {
      db = nullptr;
      rc = sqlite3_open_v2((FileUri(path) + "?immutable=1").c_str(), &db, SQLITE_OPEN_READONLY | SQLITE_OPEN_URI,
                           nullptr);
      db_.reset(db);
      if (rc == SQLITE_OK) rc = Probe();
    }
    if (rc != SQLITE_OK) Fail("not a readable rosbag2 sqlite3 database");
    ReadTopics();
  }

  bool indexed() const override { return true; }  // SQLite's own index on the timestamp

  void Survey(Ros2Survey* survey) override {
    Statement q = Prepare("SELECT topic_id, COUNT(*), MIN(timestamp), MAX(timestamp) FROM messages GROUP BY topic_id");
    for (const auto& [id, topic] : topics_) {
      Ros2Topic& t = survey->topics[topic.name];
      t.type = topic.type;
      t.encoding = topic.encoding;
    }
    int rc;
    while ((rc = sqlite3_step(q.get())) == SQLITE_ROW) {
      const auto topic = topics_.find(sqlite3_column_int64(q.get(), 0));
      if (topic == topics_.end()) continue;  // messages of an undeclared topic: never read
      survey->topics[topic->second.name].messages += sqlite3_column_int64(q.get(), 1);
      survey->first_ns = std::min(survey->first_ns, AsTime(sqlite3_column_int64(q.get(), 2)));
      survey->last_ns = std::max(survey->last_ns, AsTime(sqlite3_column_int64(q.get(), 3)));
    }
    if (rc != SQLITE_DONE) Fail("its messages cannot be read");
  }

  void Messages(const std::set<std::string>& topics, std::uint64_t begin_ns, std::uint64_t end_ns,
                const Ros2MessageFn& fn) override {
    const auto clamp = [](std::uint64_t t) {
      return static_cast<sqlite3_int64>(std::min<std::uint64_t>(t, std::numeric_limits<sqlite3_int64>::max()));
    };
    std::string ids;
    for (const auto& [id, topic] : topics_)
      if (topics.count(topic.name)) {
        if (!ids.empty()) ids += ',';
        ids += std::to_string(id);
      }
    if (ids.empty()) return;
    const std::string sql = "SELECT topic_id, timestamp, data FROM messages WHERE topic_id IN (" + ids +
                            ") AND timestamp BETWEEN ?1 AND ?2 ORDER BY timestamp, id";
    Statement q = Prepare(sql.c_str());
    sqlite3_bind_int64(q.get(), 1, clamp(begin_ns));
    sqlite3_bind_int64(q.get(), 2, clamp(end_ns));
    int rc;
    while ((rc = sqlite3_step(q.get())) == SQLITE_ROW) {
      const auto topic = topics_.find(sqlite3_column_int64(q.get(), 0));
      if (topic == topics_.end()) continue;
      static const std::uint8_t kEmpty = 0;
      const void* blob = sqlite3_column_blob(q.get(), 2);  // null for an empty (or NULL) blob
      const int size = blob ? sqlite3_column_bytes(q.get(), 2) : 0;
      fn(topic->second.name, AsTime(sqlite3_column_int64(q.get(), 1)),
         blob ? static_cast<const std::uint8_t*>(blob) : &kEmpty, static_cast<std::uint64_t>(std::max(size, 0)));
    }
    if (rc != SQLITE_DONE) Fail("its messages cannot be read");
  }

 private:
  struct Close {
    void operator()(sqlite3* db) const { sqlite3_close(db); }
  };
  struct Finalize {
    void operator()(sqlite3_stmt* s) const { sqlite3_finalize(s); }
  };
  using Statement = std::unique_ptr<sqlite3_stmt, Finalize>;

  struct Topic {
    std::string name, type, encoding;
  };

  [[noreturn]] void Fail(const std::string& what) const {
    const char* why = db_ ? sqlite3_errmsg(db_.get()) : "out of memory";
    throw InputError(path_ + ": " + what + " (sqlite: " + why + ")");
  }

  // Opening is lazy: the first statement reads the file's header.
  int Probe() {
    sqlite3_stmt* s = nullptr;
    int rc = sqlite3_prepare_v2(db_.get(), "SELECT count(*) FROM sqlite_master", -1, &s, nullptr);
    if (rc == SQLITE_OK) rc = sqlite3_step(s) == SQLITE_ROW ? SQLITE_OK : sqlite3_errcode(db_.get());
    sqlite3_finalize(s);
    return rc;
  }

  Statement Prepare(const char* sql) {
    sqlite3_stmt* s = nullptr;
    if (sqlite3_prepare_v2(db_.get(), sql, -1, &s, nullptr) != SQLITE_OK)
      Fail("not a rosbag2 database: it has no topics and messages tables of rosbag2's schema");
    return Statement(s);
  }

  void ReadTopics() {
    Statement q = Prepare("SELECT id, name, type, serialization_format FROM topics");
    int rc;
    auto text = [&](int column) {
      const unsigned char* t = sqlite3_column_text(q.get(), column);
      return t ? std::string(reinterpret_cast<const char*>(t)) : std::string();
    };
    while ((rc = sqlite3_step(q.get())) == SQLITE_ROW) topics_[sqlite3_column_int64(q.get(), 0)] = {text(1), text(2), text(3)};
    if (rc != SQLITE_DONE) Fail("its topics cannot be read");
  }

  std::string path_;
  std::unique_ptr<sqlite3, Close> db_;
  std::map<sqlite3_int64, Topic> topics_;
};

}  // namespace

std::unique_ptr<Ros2Storage> OpenSqlite(const std::string& path) { return std::make_unique<SqliteStorage>(path); }

}  // namespace slipnav::perception::internal
