#include <warpvis/grid/CellQuality.h>
#include <warpvis/pipeline/FieldChoice.h>

#include <sstream>

namespace warpvis::pipeline {

namespace {

struct Read {
  render::ValueSummary summary;
  std::vector<std::string> notes;  // zones left out
};

// Field f at `step` over `zones`, summarised with the zones' weights; an error only when no
// zone can be read.
Result<Read> readField(const dataset::Dataset& dataset, std::size_t f, std::size_t step,
                       const std::vector<std::size_t>& zones, std::span<const std::vector<float>> weights) {
  Read r;
  std::vector<std::vector<float>> values, readWeights;  // of the zones read
  std::optional<Error> firstError;
  for (std::size_t k = 0; k < zones.size(); ++k) {
    const std::size_t z = zones[k];
    auto v = dataset.readScalars(f, step, z);
    if (v) {
      values.push_back(std::move(*v));
      readWeights.push_back(weights[k]);
      continue;
    }
    r.notes.push_back("field '" + dataset.fields()[f].name + "' at step " + std::to_string(step) + ", zone " +
                      std::to_string(z) + ": " + v.error().message + " (left out)");
    if (!firstError) firstError = v.error();
  }
  if (values.empty() && firstError) return *firstError;
  r.summary = render::summariseValues(values, readWeights);
  return r;
}

}  // namespace

Result<FieldChoice> chooseField(const dataset::Dataset& dataset, std::size_t step,
                                const std::vector<std::size_t>& zones, std::optional<std::size_t> requested,
                                std::span<const std::vector<float>> weightsIn) {
  std::vector<std::size_t> shown = zones;
  if (shown.empty()) {
    for (std::size_t z = 0; z < dataset.zones().size(); ++z) shown.push_back(z);
  }
  std::vector<std::vector<float>> computed;
  std::span<const std::vector<float>> weights = weightsIn;
  if (weights.size() != shown.size()) {
    for (std::size_t z : shown) computed.push_back(grid::nodeVolumes(dataset.zones()[z]));
    weights = computed;
  }
  const std::size_t fields = dataset.fields().size();
  if (fields == 0) return makeError(ErrorCode::InvalidArgument, dataset.name() + ": the dataset has no fields");
  if (requested && *requested >= fields) {
    return makeError(ErrorCode::InvalidArgument, "field " + std::to_string(*requested) + " is out of range (" +
                                                     std::to_string(fields) + " fields)");
  }
  FieldChoice choice;
  std::string passed;  // "'density' (1)" of the constant fields passed over
  const std::size_t first = requested.value_or(0), end = requested ? first + 1 : fields;
  for (std::size_t f = first; f < end; ++f) {
    auto r = readField(dataset, f, step, shown, weights);
    if (!r) return r.error();
    if (!requested && r->summary.constant() && f + 1 < end) {
      std::ostringstream o;
      o << (passed.empty() ? "" : ", ") << "'" << dataset.fields()[f].name << "' (" << r->summary.min << ")";
      passed += o.str();
      choice.constantFields.push_back(dataset.fields()[f].name);
      continue;
    }
    if (!requested && r->summary.constant() && !choice.constantFields.empty()) {
      // Every field is constant: open the first, saying so.
      auto firstRead = readField(dataset, 0, step, shown, weights);
      if (!firstRead) return firstRead.error();
      choice.constantFields.push_back(dataset.fields()[f].name);
      choice.field = 0;
      choice.summary = firstRead->summary;
      choice.notes = std::move(firstRead->notes);
      choice.notes.insert(choice.notes.begin(), "every field is constant at step " + std::to_string(step) +
                                                    " over the zones shown: the picture is one colour");
      return choice;
    }
    choice.field = f;
    choice.summary = r->summary;
    choice.notes = std::move(r->notes);
    if (choice.summary.constant()) {
      std::ostringstream o;
      o << "'" << dataset.fields()[f].name << "' is constant (" << choice.summary.min << ") at step " << step
        << " over the zones shown: the picture is one colour";
      choice.notes.insert(choice.notes.begin(), o.str());
    }
    break;
  }
  if (!choice.constantFields.empty()) {
    choice.notes.insert(choice.notes.begin(), passed + (choice.constantFields.size() == 1 ? " is" : " are") +
                                                  " constant at step " + std::to_string(step) +
                                                  " over the zones shown (one colour, nothing to see): showing '" +
                                                  dataset.fields()[choice.field].name + "'");
  }
  return choice;
}

}  // namespace warpvis::pipeline
