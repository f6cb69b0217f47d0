// A real PostgreSQL server for tests: a fresh cluster in a new temporary
// directory, reachable only through a Unix socket in that directory (no TCP),
// with trust authentication, stopped and removed with the object.
//
// The cluster is independent of any other on the machine (the one Debian's
// postgresql-common may have created and started is neither used nor touched).
// Its databases collate text with ICU's en-US, as a typical production cluster
// does ("Bob" after "alice"), so that a store relying on the database's
// collation for an order the interface gives is caught.
//
// Root: initdb and postgres refuse to run as root, so a process running as
// root runs them as the system user `postgres` (created by postgresql-common,
// which postgresql-15 depends on), or `nobody` when there is none; the
// directory is owned by that user. Nothing else changes identity.
//
// The programs: initdb and postgres of /usr/lib/postgresql/15/bin (Debian's
// postgresql-15), or of $SKELETONLAB_POSTGRES_BINDIR when set, or of the
// newest other /usr/lib/postgresql/N/bin.
//
// A crash of the test process does not leave the server running: it is the
// child of a small watchdog process that stops it (a fast shutdown) and
// removes the directory when the test process is gone.
#pragma once

#include <sys/types.h>

#include <cstddef>
#include <memory>
#include <string>

namespace skeletonlab::testing {

class PostgresServer {
 public:
  // Starts a server in a new temporary directory. Returns nullptr and sets
  // *error (what failed, with the end of initdb's or the server's log) when
  // PostgreSQL is not installed or cannot start. Takes about a second or two
  // (initdb, then the start).
  static std::unique_ptr<PostgresServer> Start(std::string* error);
  // Stops the server (a fast shutdown: open sessions are ended) and removes
  // the directory.
  ~PostgresServer();

  PostgresServer(const PostgresServer&) = delete;
  PostgresServer& operator=(const PostgresServer&) = delete;

  // Creates a new empty database and returns its libpq URI,
  // "postgresql:///NAME?host=SOCKETDIR&port=PORT&user=USER". Empty on failure,
  // with *error set when given (a database of that name exists, ...).
  // PostgreSQL truncates names to 63 bytes.
  std::string CreateDatabase(const std::string& name, std::string* error = nullptr);

  // The libpq URI of database `name` on this server (created or not).
  std::string Uri(const std::string& name) const;
  // Keyword/value connection string for database `name` (for PQconnectdb).
  std::string ConnectionString(const std::string& name) const;

  // The directory of the Unix socket (the server's temporary directory).
  const std::string& socket_dir() const { return dir_; }
  // The database superuser to connect as (authentication is "trust").
  const std::string& user() const { return user_; }
  int port() const { return port_; }
  // The last `bytes` of the server's log, for failure messages.
  std::string LogTail(std::size_t bytes = 4000) const;

 private:
  PostgresServer() = default;

  std::string dir_;         // temporary directory: data/, the socket, logs
  std::string user_ = "postgres";
  int port_ = 5432;         // only names the socket file: there is no TCP
  pid_t watchdog_ = -1;     // the watchdog; the server is its child
  int stop_fd_ = -1;        // closing it tells the watchdog to stop the server
};

}  // namespace skeletonlab::testing
