// What this process holds open, read from /proc (Linux): its UDP sockets and the /dev/shm
// files any process maps or opens. The network-safety tests check these directly.
#pragma once

#include <dirent.h>
#include <unistd.h>

#include <cstdint>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace dnmpc::testing {

// Targets of the symbolic links in /proc/<pid>/fd (e.g. "socket:[1234]", "/dev/shm/x").
inline std::vector<std::string> openFileTargets(const std::string& pid) {
  std::vector<std::string> targets;
  const std::string fd_dir = "/proc/" + pid + "/fd";
  DIR* directory = opendir(fd_dir.c_str());
  if (directory == nullptr) return targets;
  while (dirent* entry = readdir(directory)) {
    if (entry->d_name[0] == '.') continue;
    char buffer[4096];
    const std::string link = fd_dir + "/" + entry->d_name;
    const ssize_t length = readlink(link.c_str(), buffer, sizeof(buffer) - 1);
    if (length > 0) targets.emplace_back(buffer, static_cast<std::size_t>(length));
  }
  closedir(directory);
  return targets;
}

struct UdpSocket {
  std::string local_address;  // dotted quad, or an IPv6 hex string for udp6
  std::uint32_t local_port = 0;
  bool ipv6 = false;
};

// UDP sockets (IPv4 and IPv6) owned by this process.
inline std::vector<UdpSocket> ownUdpSockets() {
  std::set<std::string> inodes;
  for (const std::string& target : openFileTargets("self")) {
    if (target.rfind("socket:[", 0) == 0) inodes.insert(target.substr(8, target.size() - 9));
  }
  std::vector<UdpSocket> sockets;
  for (const bool ipv6 : {false, true}) {
    std::ifstream table(ipv6 ? "/proc/self/net/udp6" : "/proc/self/net/udp");
    std::string line;
    std::getline(table, line);  // header
    while (std::getline(table, line)) {
      std::istringstream fields(line);
      std::vector<std::string> columns;
      for (std::string column; fields >> column;) columns.push_back(column);
      if (columns.size() < 10 || inodes.count(columns[9]) == 0) continue;
      const std::string& local = columns[1];  // HEXADDR:HEXPORT, address in host byte order
      const std::size_t colon = local.find(':');
      UdpSocket socket;
      socket.ipv6 = ipv6;
      socket.local_port =
          static_cast<std::uint32_t>(std::stoul(local.substr(colon + 1), nullptr, 16));
      if (ipv6) {
        socket.local_address = local.substr(0, colon);
      } else {
        const std::uint32_t address =
            static_cast<std::uint32_t>(std::stoul(local.substr(0, colon), nullptr, 16));
        socket.local_address =
            std::to_string(address & 0xff) + "." + std::to_string((address >> 8) & 0xff) + "." +
            std::to_string((address >> 16) & 0xff) + "." + std::to_string((address >> 24) & 0xff);
      }
      sockets.push_back(socket);
    }
  }
  return sockets;
}

// Names of the entries in /dev/shm.
inline std::set<std::string> sharedMemoryEntries() {
  std::set<std::string> names;
  DIR* directory = opendir("/dev/shm");
  if (directory == nullptr) return names;
  while (dirent* entry = readdir(directory)) {
    if (entry->d_name[0] != '.') names.insert(entry->d_name);
  }
  closedir(directory);
  return names;
}

// /dev/shm entries that process `pid` ("self" or a number) maps or holds open.
inline std::set<std::string> sharedMemoryInUse(const std::string& pid) {
  std::set<std::string> names;
  const std::string prefix = "/dev/shm/";
  for (const std::string& target : openFileTargets(pid)) {
    if (target.rfind(prefix, 0) == 0) names.insert(target.substr(prefix.size()));
  }
  std::ifstream maps("/proc/" + pid + "/maps");
  for (std::string line; std::getline(maps, line);) {
    const std::size_t at = line.find(prefix);
    if (at == std::string::npos) continue;
    std::string name = line.substr(at + prefix.size());
    const std::size_t deleted = name.find(" (deleted)");
    if (deleted != std::string::npos) name.resize(deleted);
    names.insert(name);
  }
  return names;
}

// /dev/shm entries that some running process (any we may inspect) maps or holds open.
inline std::set<std::string> sharedMemoryInUseByAnyProcess() {
  std::set<std::string> names;
  DIR* directory = opendir("/proc");
  if (directory == nullptr) return names;
  while (dirent* entry = readdir(directory)) {
    const std::string pid = entry->d_name;
    if (pid.empty() || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    for (const std::string& name : sharedMemoryInUse(pid)) names.insert(name);
  }
  closedir(directory);
  return names;
}

}  // namespace dnmpc::testing
