// the pusher panel: load a policy (or the random / heuristic pusher), see its preference over
// pushes as a heat map over the object image (p of each start cell; p of each end cell for the
// hovered start), the top proposals; click one to preview it in a copy of the world on a worker
// (flags, solver verdict, reward, images before / after); Apply commits it to the scene
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "engine/pusher/push_oracle.h"
#include "engine/tamp/solver.h"
#include "ui/engine_convert.h"
#include "ui/panel.h"
#include "ui/panels/image_overlay.h"
#include "ui/panels/pusher_world.h"

namespace pushtamp::ui {

namespace {

constexpr int kListed = 8;  // proposals listed

const char* kKinds[] = {"learned", "heuristic", "random"};

class PusherPanel : public Panel {
 public:
  const char* title() const override { return "Pusher"; }
  const char* slot() const override { return "push"; }

  void Draw(StudioState& s, JobQueue& jobs) override {
    PusherView& v = s.pusher;
    if (v.request_preview >= 0 && v.request_preview < static_cast<int>(v.proposals.size())) {
      v.selected = pending_preview_ = v.request_preview;
      v.preview.reset();
    }
    v.request_preview = -1;
    const bool busy = jobs.busy("pusher");
    // the pusher the view asks for is loaded first, then proposals follow the scene
    if (!busy) {
      if (!world_ || loaded_kind_ != v.kind || loaded_policy_ != v.policy) {
        if (!load_failed_ || failed_kind_ != v.kind || failed_policy_ != v.policy) Load(s, jobs);
      } else if (pending_preview_ >= 0) {
        Preview(s, jobs, pending_preview_);
      } else if (v.proposals_version != s.scene_version) {
        Propose(s, jobs);
      }
    }
    DrawControls(s, jobs, busy);
    DrawHeatMap(s);
    DrawPreview(s, jobs);
    ImGui::Separator();
    ImGui::BeginChild("##proposals");
    DrawProposals(s);
    ImGui::EndChild();
  }

 private:
  void DrawControls(StudioState& s, JobQueue& jobs, bool busy) {
    PusherView& v = s.pusher;
    int kind = 0;
    for (int k = 0; k < 3; ++k) kind = v.kind == kKinds[k] ? k : kind;
    ImGui::SetNextItemWidth(110);
    if (ImGui::Combo("pusher", &kind, kKinds, 3)) v.kind = kKinds[kind];
    RecordWidget(s, "pusher.kind");
    ImGui::SameLine();
    ImGui::BeginDisabled(busy);
    if (ImGui::Button("Propose")) v.proposals_version = -1;
    ImGui::EndDisabled();
    RecordWidget(s, "pusher.propose", !busy);
    if (busy) {
      ImGui::SameLine();
      if (ImGui::Button("Cancel")) jobs.Cancel("pusher");
      RecordWidget(s, "pusher.cancel");
      ImGui::SameLine();
      ImGui::TextDisabled("%s...", doing_.c_str());
    }
    if (v.kind == "learned") {
      if (policy_buffer_[0] == 0 && v.policy.empty()) {
        std::snprintf(policy_buffer_, sizeof(policy_buffer_), "%s", pusher::DefaultPolicyPath().c_str());
      }
      ImGui::SetNextItemWidth(-60);
      ImGui::InputText("##policy", policy_buffer_, sizeof(policy_buffer_));
      RecordWidget(s, "pusher.policy");
      ImGui::SameLine();
      if (ImGui::Button("Load")) {
        v.policy = policy_buffer_ == pusher::DefaultPolicyPath() ? "" : policy_buffer_;
        load_failed_ = false;
        world_.reset();
      }
      RecordWidget(s, "pusher.load");
    }
    StatusText(s, v.loaded, v.status.empty() ? "loading..." : v.status);
  }

  // the object image with p(start) per cell, or p(end | hovered start)
  void DrawHeatMap(StudioState& s) {
    PusherView& v = s.pusher;
    const perception::GridSpec& g = s.observation.object_grid;
    const double ex = g.max_xy_m.x() - g.min_xy_m.x(), ey = g.max_xy_m.y() - g.min_xy_m.y();
    const float avail = ImGui::GetContentRegionAvail().x;
    const float max_h = std::max(0.3f * ImGui::GetContentRegionAvail().y, 60.0f);
    const float w = std::floor(std::min(avail, max_h * static_cast<float>(ey / ex)));
    const float h = std::floor(w * static_cast<float>(ex / ey));
    const ImVec2 p0 = ImGui::GetCursorScreenPos();
    ImGui::InvisibleButton("##heat", ImVec2(std::max(w, 1.0f), std::max(h, 1.0f)));
    RecordWidget(s, "pusher.heat");
    const ImageOnScreen image{p0.x, p0.y, w, h, g.min_xy_m, g.max_xy_m};
    const ImVec2 m = ImGui::GetIO().MousePos;
    int hx = 0, hy = 0;
    const bool hovered =
        ImGui::IsItemHovered() && image.Inside(m.x, m.y) && s.grid.CellOf(image.ToWorld(m.x, m.y), &hx, &hy);
    if (!s.objects_texture.empty()) {
      ImGui::GetWindowDrawList()->AddImage(s.objects_texture.imgui_id(), p0, ImVec2(p0.x + w, p0.y + h));
    }
    const int ny = s.grid.ny, n = v.cells;
    if (n == s.grid.nx * ny && n > 0) {
      const int start = hovered ? hx * ny + hy : -1;
      std::vector<float> p(static_cast<size_t>(n));
      for (int c = 0; c < n; ++c) p[c] = start >= 0 ? v.EndProbability(start, c) : v.StartProbability(c);
      const float top = *std::max_element(p.begin(), p.end());
      const Eigen::Vector4f colour = start >= 0 ? s.config.Colour("end_cell") : s.config.Colour("start_cell");
      for (int c = 0; c < n && top > 0; ++c) {
        if (p[c] <= 0.0F) continue;
        Eigen::Vector4f rgba = colour;
        rgba.w() = 0.85f * std::sqrt(p[c] / top);
        FillCell(s, image, Eigen::Vector2i(c / ny, c % ny), rgba);
      }
      if (start >= 0) FillCell(s, image, Eigen::Vector2i(hx, hy), Eigen::Vector4f(1, 1, 1, 0.6f));
    }
    DrawGridOverlay(s, image, false);
    // the proposals as arrows, the previewed one thick
    for (int i = static_cast<int>(v.proposals.size()) - 1; i >= 0; --i) {
      const PushCells& c = v.proposals[i].cells;
      const bool selected = i == v.selected;
      DrawPushArrow(s, image, {c.sx, c.sy}, {c.ex, c.ey},
                    selected ? s.config.Colour("arrow") : Eigen::Vector4f(0.3f, 0.8f, 1.0f, 0.7f), selected ? 3.0f : 1.5f);
    }
    if (hovered) {
      ImGui::BeginTooltip();
      const int c = hx * ny + hy;
      ImGui::Text("cell (%d, %d): p(start) %.4f", hx, hy, n ? v.StartProbability(c) : 0.0f);
      ImGui::TextDisabled("the map shows p(end | this start)");
      ImGui::EndTooltip();
    }
    ImGui::TextDisabled("%s", v.heat_source.c_str());
  }

  void DrawProposals(StudioState& s) {
    PusherView& v = s.pusher;
    for (int i = 0; i < static_cast<int>(v.proposals.size()); ++i) {
      const Proposal& p = v.proposals[i];
      char label[200];
      std::snprintf(label, sizeof(label), "%d. (%d,%d)->(%d,%d)  p %.4f%s##proposal%d", i + 1, p.cells.sx, p.cells.sy,
                    p.cells.ex, p.cells.ey, p.probability,
                    std::isnan(p.value) ? "" : ("  V " + std::to_string(p.value).substr(0, 6)).c_str(), i);
      if (ImGui::Selectable(label, v.selected == i)) {
        v.selected = i;
        v.preview.reset();
        pending_preview_ = i;
      }
      RecordWidget(s, "pusher.proposal." + std::to_string(i));
      if (!p.why.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", p.why.c_str());
    }
    if (v.proposals.empty()) ImGui::TextDisabled("no proposals yet");
  }

  void DrawPreview(StudioState& s, JobQueue&) {
    PusherView& v = s.pusher;
    ImGui::Separator();
    if (pending_preview_ >= 0) {
      ImGui::TextDisabled("previewing proposal %d in a copy of the world...", pending_preview_ + 1);
      return;
    }
    if (!v.preview) {
      ImGui::TextDisabled("click a proposal to preview it");
      return;
    }
    const PushPreview& p = *v.preview;
    const PushOutcome& o = p.push;
    auto flag = [&](const char* name, const PushFlag& f) {
      ImGui::PushStyleColor(ImGuiCol_Text, ToImVec4(s.config.Colour(f.ok ? "valid" : "invalid")));
      ImGui::Text("%s %s", name, f.ok ? "yes" : "no ");
      ImGui::PopStyleColor();
      ImGui::SameLine();
      ImGui::TextWrapped("%s", f.reason.c_str());
    };
    flag("Valid_i", o.valid_i);
    flag("Valid_e", o.valid_e);
    flag("Valid_c", o.valid_c);
    StatusText(s, p.solvable,
               "solver after it: " + p.solve_status + (p.solver_called ? " (" + std::to_string(p.solve_s).substr(0, 4) + " s)" : " (not asked: invalid push)") +
                   "   reward " + std::to_string(p.reward).substr(0, 5));
    RecordWidget(s, "pusher.verdict");
    const bool current = p.scene_version == s.scene_version;
    ImGui::BeginDisabled(!current);
    if (ImGui::Button("Apply")) {
      s.CommitPush(o, "applied proposal (" + std::to_string(o.cells.sx) + "," + std::to_string(o.cells.sy) + ")->(" +
                          std::to_string(o.cells.ex) + "," + std::to_string(o.cells.ey) + "): " +
                          (o.valid ? "valid" : "invalid") + ", solver " + p.solve_status);
      ++v.applied;
      v.preview.reset();
      v.selected = -1;
    }
    ImGui::EndDisabled();
    RecordWidget(s, "pusher.apply", current);
    if (!current) {
      ImGui::SameLine();
      ImGui::TextDisabled("the scene changed since this preview");
    }
    UploadPreview(p);
    const float tw = std::floor((ImGui::GetContentRegionAvail().x - 3 * ImGui::GetStyle().ItemSpacing.x) / 4);
    const perception::GridSpec& g = s.observation.object_grid;
    const float th = std::floor(tw * static_cast<float>((g.max_xy_m.x() - g.min_xy_m.x()) / (g.max_xy_m.y() - g.min_xy_m.y())));
    const Texture* t[2] = {&before_, &after_};
    for (int k = 0; k < 2; ++k) {
      if (!t[k]->empty()) ImGui::Image(t[k]->imgui_id(), ImVec2(tw, th));
      ImGui::SameLine();
    }
    ImGui::TextDisabled("before / after");
  }

  void UploadPreview(const PushPreview& p) {
    if (uploaded_id_ == p.id) return;
    uploaded_id_ = p.id;
    before_.Upload(p.push.objects_before);
    after_.Upload(p.push.objects_after);
  }

  void Load(StudioState& s, JobQueue& jobs) {
    const std::string kind = s.pusher.kind, policy = s.pusher.policy;
    s.pusher.loaded = false;
    s.pusher.status = "loading the " + kind + " pusher...";
    doing_ = "loading";
    jobs.Submit("pusher", [this, kind, policy](const CancelFlag&) -> JobQueue::Apply {
      try {
        std::shared_ptr<PusherWorld> w = MakePusherWorld(kind, policy);
        return [this, w, kind, policy](StudioState& st) {
          world_ = w;
          loaded_kind_ = kind;
          loaded_policy_ = policy;
          st.pusher.loaded = true;
          st.pusher.status = w->description;
          st.pusher.proposals_version = -1;
          st.log.Info("pusher: " + w->description);
        };
      } catch (const std::exception& e) {
        const std::string what = e.what();
        return [this, what, kind, policy](StudioState& st) {
          load_failed_ = true;
          failed_kind_ = kind;
          failed_policy_ = policy;
          st.pusher.status = "pusher not loaded: " + what;
          st.log.Error("pusher: " + what);
        };
      }
    });
  }

  // the proposals and the heat map for the current scene's object image
  void Propose(StudioState& s, JobQueue& jobs) {
    std::shared_ptr<PusherWorld> w = world_;
    const cv::Mat objects = s.observation.objects.clone();
    const long version = s.scene_version;
    const int nx = s.grid.nx, ny = s.grid.ny;
    s.pusher.proposals_version = version;  // asked for: not again until the scene changes
    doing_ = "proposing";
    jobs.Submit("pusher", [w, objects, version, nx, ny](const CancelFlag&) -> JobQueue::Apply {
      const int n = nx * ny;
      const bool learned = w->pusher->name() == "learned";
      // the learned policy's every combination (its heads' product: the exact marginals); the
      // others' own lists
      const int k = learned ? n * n : 256;
      const std::vector<pusher::PushProposal> all = w->pusher->Propose(objects, k);
      std::vector<float> joint(static_cast<size_t>(n) * n, 0.0F);
      double total = 0.0;
      for (const auto& p : all) total += p.probability;
      for (const auto& p : all) {
        const auto& a = p.action;
        joint[static_cast<size_t>(a.sx * ny + a.sy) * n + (a.ex * ny + a.ey)] += static_cast<float>(p.probability / total);
      }
      std::vector<Proposal> listed;
      for (size_t i = 0; i < all.size() && static_cast<int>(i) < kListed; ++i) listed.push_back(ProposalFrom(all[i]));
      const std::string source = learned ? "heat: the policy's p over all " + std::to_string(all.size()) + " pushes"
                                         : "heat: over the pusher's " + std::to_string(all.size()) + " proposals";
      return [listed, joint = std::move(joint), n, version, source](StudioState& st) {
        if (version != st.scene_version) return;  // the scene moved on; the panel asks again
        st.pusher.proposals = listed;
        st.pusher.joint = joint;
        st.pusher.cells = n;
        st.pusher.heat_source = source;
        st.pusher.selected = -1;
        st.pusher.preview.reset();
      };
    });
  }

  // the proposal executed from home in the worker's copy of the world, then the solver
  void Preview(StudioState& s, JobQueue& jobs, int index) {
    pending_preview_ = -1;
    if (index >= static_cast<int>(s.pusher.proposals.size())) return;
    std::shared_ptr<PusherWorld> w = world_;
    const scene::Scene scene = s.scene;
    const long version = s.scene_version;
    const push::PushAction action = ActionOf(s.pusher.proposals[index].cells);
    doing_ = "previewing";
    previewing_ = index;
    const long id = ++preview_serial_;
    jobs.Submit("pusher", [w, scene, version, action, index, id](const CancelFlag&) -> JobQueue::Apply {
      const pusher::PushOutcome o = w->world.oracle->Push(scene, action);
      PushPreview p;
      p.push = PushOutcomeFrom(o.push);
      p.solver_called = o.solver_called;
      p.solve_status = o.solver_called ? tamp::ToString(o.solve.status) : "-";
      p.solvable = o.solvable;
      p.reward = o.reward;
      p.solve_s = o.solve.stats.total_s;
      p.scene_version = version;
      p.id = id;
      return [p, index](StudioState& st) {
        if (p.scene_version != st.scene_version || st.pusher.selected != index) return;
        st.pusher.preview = p;
        const PushOutcome& o = p.push;
        st.log.Info("preview (" + std::to_string(o.cells.sx) + "," + std::to_string(o.cells.sy) + ")->(" +
                    std::to_string(o.cells.ex) + "," + std::to_string(o.cells.ey) + "): " +
                    (o.valid ? "valid" : "invalid") + ", solver " + p.solve_status + ", reward " +
                    std::to_string(p.reward).substr(0, 5) + " (scene unchanged)");
      };
    });
  }

  std::shared_ptr<PusherWorld> world_;
  std::string loaded_kind_, loaded_policy_;
  bool load_failed_ = false;
  std::string failed_kind_, failed_policy_;
  int pending_preview_ = -1, previewing_ = -1;
  std::string doing_;
  char policy_buffer_[512] = {0};
  Texture before_, after_;
  long uploaded_id_ = -1, preview_serial_ = 0;
};

}  // namespace

std::unique_ptr<Panel> MakePusherPanel() { return std::make_unique<PusherPanel>(); }

}  // namespace pushtamp::ui
