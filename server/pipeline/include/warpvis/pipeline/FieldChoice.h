#pragma once
// Which field a dataset opens with, and what its values look like: the first field that is not
// constant at the step over the zones shown (the LOx post's density is 1 everywhere; a picture of
// it is one colour), with the fields passed over named, and the chosen field's ValueSummary for
// the default transfer function (render/DefaultScene.h). Used by the daemon's open and by
// `warpvis render/play/report` when no field is given, so all of them open the same picture.

#include <warpvis/dataset/Dataset.h>
#include <warpvis/render/DefaultScene.h>

#include <optional>
#include <span>
#include <string>
#include <vector>

namespace warpvis::pipeline {

struct FieldChoice {
  std::size_t field = 0;
  render::ValueSummary summary;             // of the field at the step over the zones read, by volume
  std::vector<std::string> constantFields;  // the fields passed over
  std::vector<std::string> notes;           // for the user: fields passed over and why, zones unread
};

// `requested`: that field, summarised. Otherwise the fields in order until one is not constant
// (every field constant: the first, with a note). `zones`: dataset zones to read (empty: all);
// a zone whose step cannot be read is left out with a note, and when none can be read the first
// error is returned. `weights`: the zones' grid::nodeVolumes in `zones` order (empty: computed).
Result<FieldChoice> chooseField(const dataset::Dataset& dataset, std::size_t step,
                                const std::vector<std::size_t>& zones,
                                std::optional<std::size_t> requested = std::nullopt,
                                std::span<const std::vector<float>> weights = {});

}  // namespace warpvis::pipeline
