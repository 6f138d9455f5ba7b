#include "gendyn/emit/schedule.hpp"

#include <set>
#include <utility>

namespace gendyn::emit {

std::vector<std::size_t> schedule_for_pressure(const std::vector<std::vector<std::size_t>>& refs,
                                               const std::vector<char>& defines) {
  const std::size_t n = refs.size();
  std::vector<std::vector<std::size_t>> users(n);
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t r : refs[i]) users[r].push_back(i);
  std::vector<std::size_t> remaining(n), waiting(n);  // unwritten readers; unwritten operands
  for (std::size_t i = 0; i < n; ++i) {
    remaining[i] = users[i].size();
    waiting[i] = refs[i].size();
  }
  std::vector<char> written(n, 0);
  std::vector<long> score(n, 0);  // values live after it minus before: born - ended
  auto score_of = [&](std::size_t i) {
    long s = defines[i] && remaining[i] > 0 ? 1 : 0;
    for (std::size_t r : refs[i]) s -= remaining[r] == 1 ? 1 : 0;
    return s;
  };
  std::set<std::pair<long, std::size_t>> ready;
  for (std::size_t i = 0; i < n; ++i)
    if (waiting[i] == 0) ready.insert({score[i] = score_of(i), i});
  std::vector<std::size_t> order;
  order.reserve(n);
  while (!ready.empty()) {
    const std::size_t i = ready.begin()->second;
    ready.erase(ready.begin());
    written[i] = 1;
    order.push_back(i);
    for (std::size_t r : refs[i]) {
      if (--remaining[r] != 1) continue;
      for (std::size_t u : users[r]) {  // the last reader of r would now end it
        if (written[u] || waiting[u] != 0) continue;
        ready.erase({score[u], u});
        ready.insert({score[u] = score_of(u), u});
      }
    }
    for (std::size_t u : users[i])
      if (--waiting[u] == 0) ready.insert({score[u] = score_of(u), u});
  }
  return order;
}

}  // namespace gendyn::emit
