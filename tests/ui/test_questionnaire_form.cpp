// The questionnaires on the participant's screen: the NASA-TLX form as the official one
// (21 ticks per scale counted from its pixels, no numbers), answers required before
// Submit, keyboard and mouse operation, the answers and scores the core computes, and the
// German translation.
//
// SCS_QUESTIONNAIRE_SHOT=FILE.png saves the TLX form the pixel test counts (docs/).
#include <gtest/gtest.h>

#include <QAbstractButton>
#include <QApplication>
#include <QImage>
#include <QLabel>
#include <QPushButton>
#include <QRegularExpression>
#include <QScrollArea>
#include <QSignalSpy>
#include <QTest>
#include <cstdlib>

#include "core/study/questionnaire_scoring.h"
#include "core/study/session_answers.h"
#include "support/ui_fixture.h"
#include "ui/likert_row.h"
#include "ui/participant_texts.h"
#include "ui/questionnaire_form.h"
#include "ui/tlx_scale.h"
#include "ui/translations.h"

namespace scs::test {
namespace {

using study::Questionnaire;
using study::QuestionnaireKind;
using ui::QuestionnaireForm;
using ui::TlxScaleWidget;

Questionnaire standard(QuestionnaireKind kind, const std::string& id) {
  Questionnaire q;
  q.id = id;
  q.kind = kind;
  q.title = id;
  return q;
}

std::vector<std::string> subscale_ids() {
  std::vector<std::string> ids;
  for (int s = 0; s < study::kTlxScales; ++s) {
    ids.emplace_back(study::tlx_scale_id(static_cast<study::TlxScale>(s)));
  }
  return ids;
}

// Runs of dark pixels along the middle row of a scale's tick band, in `image` (a grab of
// `root`, which contains the scale).
int dark_runs(const QImage& image, const QWidget* root, const TlxScaleWidget* scale) {
  const QRect band = scale->tick_band();
  const QPoint origin = scale->mapTo(root, band.topLeft());
  const int y = origin.y() + band.height() / 2;
  int runs = 0;
  bool dark = false;
  for (int x = origin.x() - 4; x <= origin.x() + band.width() + 4; ++x) {
    const bool d = qGray(image.pixel(x, y)) < 128;
    if (d && !dark) ++runs;
    dark = d;
  }
  return runs;
}

// Scrolls the form so that `w` is in view: a click lands on what it aims at.
template <typename W>
W* in_view(const QuestionnaireForm& form, W* w) {
  QApplication::processEvents();  // the layout after the last answer first
  form.findChild<QScrollArea*>()->ensureWidgetVisible(w);
  QApplication::processEvents();
  return w;
}

QStringList label_texts(const QWidget& w) {
  QStringList texts;
  for (const QLabel* l : w.findChildren<QLabel*>()) texts << l->text();
  for (const QAbstractButton* b : w.findChildren<QAbstractButton*>()) texts << b->text();
  return texts;
}

class QuestionnaireFormTest : public UiTest {
 protected:
  void TearDown() override {
    ui::install_translator("en");
    UiTest::TearDown();
  }
};

TEST_F(QuestionnaireFormTest, TheTlxFormDrawsTwentyOneTicksPerScaleAndShowsNoNumbers) {
  QuestionnaireForm form(standard(QuestionnaireKind::kNasaTlx, "nasa_tlx"));
  form.resize(760, 900);
  form.show();
  QApplication::processEvents();
  const QImage image = form.body()->grab().toImage();
  if (const char* out = std::getenv("SCS_QUESTIONNAIRE_SHOT")) {
    ASSERT_TRUE(image.save(QString::fromLocal8Bit(out)));
  }

  for (const std::string& id : subscale_ids()) {
    const TlxScaleWidget* scale = form.tlx_scale(id);
    ASSERT_NE(scale, nullptr) << id;
    EXPECT_EQ(dark_runs(image, form.body(), scale), 21) << id;
  }
  const QStringList texts = label_texts(form);
  const QRegularExpression digit(QStringLiteral("[0-9]"));
  for (const QString& t : texts) EXPECT_FALSE(t.contains(digit)) << t.toStdString();
  EXPECT_EQ(texts.count(QStringLiteral("Very Low")), 5);
  EXPECT_EQ(texts.count(QStringLiteral("Very High")), 5);
  EXPECT_EQ(texts.count(QStringLiteral("Perfect")), 1);
  EXPECT_EQ(texts.count(QStringLiteral("Failure")), 1);
  EXPECT_TRUE(texts.contains(QStringLiteral("How mentally demanding was the task?")));
}

TEST_F(QuestionnaireFormTest, SubmitStaysDisabledAndSaysWhatIsMissingUntilEverythingIsAnswered) {
  QuestionnaireForm form(standard(QuestionnaireKind::kNasaTlx, "nasa_tlx"));
  QSignalSpy submitted(&form, &QuestionnaireForm::submitted);
  EXPECT_FALSE(form.complete());
  EXPECT_FALSE(form.submit_button()->isEnabled());
  EXPECT_TRUE(form.missing_label()->text().contains(QStringLiteral("Mental Demand")));
  const std::vector<std::string> ids = subscale_ids();
  for (std::size_t i = 0; i + 1 < ids.size(); ++i) form.tlx_scale(ids[i])->set_value(50);
  EXPECT_FALSE(form.complete());
  EXPECT_FALSE(form.submit_button()->isEnabled());
  EXPECT_EQ(form.missing_label()->text(), QStringLiteral("Still to answer: Frustration"));
  QTest::mouseClick(form.submit_button(), Qt::LeftButton);
  EXPECT_EQ(submitted.count(), 0);

  form.tlx_scale("frustration")->set_value(10);
  EXPECT_TRUE(form.complete());
  EXPECT_TRUE(form.submit_button()->isEnabled());
  QTest::mouseClick(form.submit_button(), Qt::LeftButton);
  EXPECT_EQ(submitted.count(), 1);
}

TEST_F(QuestionnaireFormTest, AnOptionalCustomItemMayStayEmpty) {
  Questionnaire q;
  q.id = "preference";
  q.kind = QuestionnaireKind::kCustom;
  q.items.push_back({"preferred",
                     study::ItemKind::kChoice,
                     "Which did you prefer?",
                     7,
                     "",
                     "",
                     {"classic", "adaptive"},
                     false});
  q.items.push_back({"why", study::ItemKind::kText, "Why?", 7, "", "", {}, true});
  QuestionnaireForm form(q);
  EXPECT_FALSE(form.submit_button()->isEnabled());
  EXPECT_EQ(form.missing_label()->text(), QStringLiteral("Still to answer: Which did you prefer?"));
  QAbstractButton* adaptive = nullptr;
  for (QAbstractButton* b : form.findChildren<QAbstractButton*>()) {
    if (b->text() == QStringLiteral("adaptive")) adaptive = b;
  }
  ASSERT_NE(adaptive, nullptr);
  QTest::mouseClick(adaptive, Qt::LeftButton);
  EXPECT_TRUE(form.submit_button()->isEnabled());
  EXPECT_EQ(form.answers(), (std::map<std::string, std::string>{{"preferred", "adaptive"}}));
}

TEST_F(QuestionnaireFormTest, TheKeyboardMovesTheMarkTickByTickAndTabMovesToTheNextScale) {
  QuestionnaireForm form(standard(QuestionnaireKind::kNasaTlx, "nasa_tlx"));
  form.resize(760, 900);
  form.show();
  QApplication::setActiveWindow(&form);
  TlxScaleWidget* mental = form.tlx_scale("mental_demand");
  mental->setFocus();
  ASSERT_EQ(QApplication::focusWidget(), mental);
  QTest::keyClick(mental, Qt::Key_Right);  // an unmarked scale: the middle tick
  EXPECT_EQ(mental->value(), 50);
  QTest::keyClick(mental, Qt::Key_Right);
  EXPECT_EQ(mental->value(), 55);
  QTest::keyClick(mental, Qt::Key_Left);
  QTest::keyClick(mental, Qt::Key_Left);
  EXPECT_EQ(mental->value(), 45);
  QTest::keyClick(mental, Qt::Key_Home);
  QTest::keyClick(mental, Qt::Key_Left);
  EXPECT_EQ(mental->value(), 0);
  QTest::keyClick(mental, Qt::Key_End);
  EXPECT_EQ(mental->value(), 100);
  EXPECT_EQ(form.answers().at("mental_demand"), "100");

  QTest::keyClick(mental, Qt::Key_Tab);
  EXPECT_EQ(QApplication::focusWidget(), form.tlx_scale("physical_demand"));
  QTest::keyClick(QApplication::focusWidget(), Qt::Key_Left);
  EXPECT_EQ(form.tlx_scale("physical_demand")->value(), 50);
}

TEST_F(QuestionnaireFormTest, ArrowKeysChooseOnASusRow) {
  QuestionnaireForm form(standard(QuestionnaireKind::kSus, "sus"));
  form.show();
  QApplication::setActiveWindow(&form);
  ui::LikertRow* row = form.likert_row("item_3");
  ASSERT_NE(row, nullptr);
  QTest::mouseClick(row->button(2), Qt::LeftButton);
  EXPECT_EQ(row->value(), 2);
  QTest::keyClick(row->button(2), Qt::Key_Right);
  EXPECT_EQ(row->value(), 3);
  EXPECT_EQ(form.answers().at("item_3"), "3");
}

TEST_F(QuestionnaireFormTest, ClickedTicksAndPairsGiveTheCoreScoresOfTheWeightedTlx) {
  QuestionnaireForm form(standard(QuestionnaireKind::kNasaTlxWeighted, "nasa_tlx_weighted"));
  form.resize(760, 900);
  form.show();
  const std::vector<std::string> ids = subscale_ids();
  const int ticks[] = {8, 4, 7, 5, 9, 6};  // 40, 20, 35, 25, 45, 30
  study::TlxRatings ratings;
  for (std::size_t s = 0; s < ids.size(); ++s) {
    TlxScaleWidget* scale = in_view(form, form.tlx_scale(ids[s]));
    QTest::mouseClick(scale, Qt::LeftButton, {},
                      QPoint(scale->tick_x(ticks[s]) + 1, scale->tick_band().center().y()));
    ratings[s] = ticks[s] * 5;
    EXPECT_EQ(form.answers().at(ids[s]), std::to_string(ticks[s] * 5)) << ids[s];
  }
  EXPECT_FALSE(form.complete());  // the pairs are still open
  study::TlxChoices choices;
  for (int k = 0; k < study::kTlxPairs; ++k) {
    const int side = k % 3 == 0 ? 1 : 0;
    QAbstractButton* choice = in_view(form, form.pair_button(k, side));
    // On the radio button's circle: a radio button takes clicks on its circle and label only.
    QTest::mouseClick(choice, Qt::LeftButton, {}, QPoint(8, choice->height() / 2));
    const auto& pair = study::tlx_pairs()[static_cast<std::size_t>(k)];
    choices[static_cast<std::size_t>(k)] = side == 0 ? pair.first : pair.second;
    EXPECT_EQ(form.answers().at("pair_" + std::to_string(k + 1)),
              study::tlx_scale_id(*choices[static_cast<std::size_t>(k)]));
  }
  EXPECT_TRUE(form.complete());
  const std::map<std::string, double> scores = form.scores();
  EXPECT_DOUBLE_EQ(scores.at("raw"), *study::raw_tlx(ratings));
  EXPECT_DOUBLE_EQ(scores.at("weighted"), *study::weighted_tlx(ratings, choices));
  EXPECT_NE(scores.at("weighted"), scores.at("raw"));
}

TEST_F(QuestionnaireFormTest, ClickedSusAndUeqsAnswersGiveTheCoreScores) {
  QuestionnaireForm sus(standard(QuestionnaireKind::kSus, "sus"));
  sus.resize(900, 700);
  sus.show();
  const int sus_answers[] = {4, 2, 5, 1, 4, 2, 5, 1, 4, 3};
  std::array<std::optional<int>, 10> sus_values;
  for (int i = 0; i < 10; ++i) {
    ui::LikertRow* row = in_view(sus, sus.likert_row("item_" + std::to_string(i + 1)));
    ASSERT_EQ(row->points(), 5);
    QTest::mouseClick(row->button(sus_answers[i]), Qt::LeftButton);
    sus_values[static_cast<std::size_t>(i)] = sus_answers[i];
  }
  EXPECT_TRUE(sus.complete());
  EXPECT_DOUBLE_EQ(sus.scores().at("score"), *study::sus_score(sus_values));
  EXPECT_EQ(sus.answers().at("item_10"), "3");

  QuestionnaireForm ueq(standard(QuestionnaireKind::kUeqS, "ueq_s"));
  ueq.resize(900, 700);
  ueq.show();
  const int ueq_answers[] = {6, 5, 7, 6, 3, 4, 2, 5};
  std::array<std::optional<int>, 8> ueq_values;
  for (int i = 0; i < 8; ++i) {
    ui::LikertRow* row = in_view(ueq, ueq.likert_row("item_" + std::to_string(i + 1)));
    ASSERT_EQ(row->points(), 7);
    QTest::mouseClick(row->button(ueq_answers[i]), Qt::LeftButton);
    ueq_values[static_cast<std::size_t>(i)] = ueq_answers[i];
  }
  const study::UeqsScores expected = *study::ueqs_scores(ueq_values);
  EXPECT_DOUBLE_EQ(ueq.scores().at("pragmatic"), expected.pragmatic);
  EXPECT_DOUBLE_EQ(ueq.scores().at("hedonic"), expected.hedonic);
  EXPECT_DOUBLE_EQ(ueq.scores().at("overall"), expected.overall);
}

TEST_F(QuestionnaireFormTest, TheGermanFormShowsTheGermanScalesAnchorsAndButtons) {
  ASSERT_TRUE(ui::install_translator("de"));
  EXPECT_EQ(ui::installed_language(), "de");
  {
    QuestionnaireForm form(standard(QuestionnaireKind::kNasaTlx, "nasa_tlx"));
    const QStringList texts = label_texts(form);
    EXPECT_EQ(texts.count(QStringLiteral("Sehr gering")), 5);
    EXPECT_EQ(texts.count(QStringLiteral("Sehr hoch")), 5);
    EXPECT_EQ(texts.count(QStringLiteral("Perfekt")), 1);
    EXPECT_EQ(texts.count(QStringLiteral("Misserfolg")), 1);
    EXPECT_TRUE(texts.contains(QStringLiteral("Geistige Anforderungen")));
    EXPECT_TRUE(texts.contains(QStringLiteral("Wie geistig anspruchsvoll war die Aufgabe?")));
    EXPECT_EQ(form.submit_button()->text(), QStringLiteral("Absenden"));
    EXPECT_TRUE(form.missing_label()->text().startsWith(QStringLiteral("Noch offen: ")));
  }
  QuestionnaireForm sus(standard(QuestionnaireKind::kSus, "sus"));
  EXPECT_TRUE(label_texts(sus).contains(QStringLiteral("Stimme überhaupt nicht zu")));
  EXPECT_EQ(ui::ParticipantTexts::please_wait(), QStringLiteral("Bitte warten"));

  EXPECT_FALSE(ui::install_translator("fr"));
  EXPECT_EQ(ui::installed_language(), "de");
  ASSERT_TRUE(ui::install_translator("en"));
  EXPECT_EQ(ui::ParticipantTexts::please_wait(), QStringLiteral("Please wait"));
}

}  // namespace
}  // namespace scs::test
