// kpa_describe: the describe engine of the accelerator (pass 2 of hls/kpa_describe.h). For one
// kept keypoint a job, it reads the 43x43 raw window around the keypoint from the level image
// in memory, blurs it into the 37x37 descriptor window with ORB's 7x7 Gaussian (bit-exact,
// kpa_describe_blur), computes ORB's intensity-centroid moments m10, m01 over the radius-15
// circular patch inside the raw window, the angle bin by the
// exact rule kpa::AngleBin with the Q1.14 boundary tables, the 256-bit rotated BRIEF
// descriptor from the generated pattern table (kpa_describe_pattern, outside the engine: the
// two engines share it, a read port each), and emits the 48-byte output record
// (hls::PackRecord): word 0 x[15:0] y[31:16] level[39:32] score[47:40] bin[55:48]; word 1 m10
// (s32) [31:0], m01 (s32) [63:32]; words 2..5 the descriptor, test t at bit t of bits 383:128.
// Records leave in job order.
//
// Four units work on two banks (a raw window, a blurred window and the job's fields each),
// one job a bank, each unit on one job at a time and on the banks in turn:
//   kpa_describe_fetch: 43 read requests a job (one a raw window row), moments over the patch
//     rows summed 8 bytes a clock as the words arrive, raw window words into the bank;
//   kpa_describe_bin:   the angle bin, one boundary a clock (Bins + 6 cycles), as soon as the
//     job's moments are in (while its window words still arrive);
//   kpa_describe_blur:  the 43x43 raw window, one pixel a clock, through a 7x7 blur unit into
//     the bank's 37x37 blurred window (1,895 cycles), once the raw window is in;
//   kpa_describe_brief: 256 tests, one a clock (256 + 9 cycles), once bin and blurred window
//     are in.
// The blur is the engine's bottleneck: job j+1's fetch runs during job j's blur, job j's
// BRIEF during job j+1's blur, and job j+2's fetch (bank j mod 2, free once job j's
// descriptor has moved to the record register) during job j+1's blur too, so at a memory
// latency that keeps a fetch under about 1,600 cycles the blur never waits: a keypoint takes
// about 1,900 cycles (rtl_describe_test CyclesPerKeypoint). The engine never back-pressures
// read data (rd_data_ready_o is always 1); at most MetaDepth (32) requests are outstanding.
// Back-pressure on the record output stalls it only once both banks are full.
module kpa_describe (
  input  logic         clk_i,
  input  logic         rst_ni,
  // One job a keypoint.
  input  logic         job_valid_i,
  output logic         job_ready_o,
  input  logic [10:0]  job_x_i,          // level coordinates; >= 31 from every level border
  input  logic [10:0]  job_y_i,
  input  logic [3:0]   job_level_i,      // copied into the record
  input  logic [7:0]   job_score_i,      // copied into the record
  input  logic         job_bins64_i,     // 1: 64 angle bins, 0: 32
  input  logic [10:0]  job_stride_i,     // the level's width = row stride in bytes
  input  logic [63:0]  job_image_addr_i, // byte address of the level's pixel (0,0)
  // Memory reads: 1..8 consecutive aligned 64-bit words a request, words back in order.
  output logic         rd_req_valid_o,
  input  logic         rd_req_ready_i,
  output logic [63:0]  rd_req_addr_o,    // 8-byte aligned
  output logic [3:0]   rd_req_beats_o,   // 1..8
  input  logic         rd_data_valid_i,
  output logic         rd_data_ready_o,
  input  logic [63:0]  rd_data_i,        // byte at address a+i in bits 8i+7:8i
  // The record, hls::PackRecord layout: word j at bits [64j+63:64j], j = 0..5.
  output logic         rec_valid_o,
  input  logic         rec_ready_i,
  output logic [383:0] rec_data_o,
  // A read port of the pattern table (kpa_describe_pattern, shared with the other engine).
  output logic [13:0]  pat_addr_o,
  input  logic [31:0]  pat_data_i
);

  // ------------------------------------------------------------------------------------------
  // Banks: the job fields, moments and bin of the job each bank holds, and its progress.
  // ------------------------------------------------------------------------------------------
  logic [10:0] x_q [2], y_q [2];
  logic [3:0]  level_q [2];
  logic [7:0]  score_q [2];
  logic        bins64_q [2];
  logic [2:0]  align_q [2], stride_q [2];
  logic [21:0] m10_q [2], m01_q [2];
  logic [5:0]  bin_q [2];

  logic [1:0]  busy_q;     // holds a job whose record has not left
  logic [1:0]  mom_q;      // moments in, bin not started
  logic [1:0]  win_q;      // raw window in, blur not started
  logic [1:0]  blurred_q;  // blurred window in, BRIEF not started
  logic [1:0]  binned_q;   // bin known, BRIEF not started
  logic        fill_bank_q, bin_bank_q, blur_bank_q, brief_bank_q;

  logic        fetch_job_ready, fetch_job_valid, accept;
  logic        mom_valid, mom_bank, win_valid, win_bank;
  logic [21:0] m10, m01;
  logic        bin_busy, bin_done, bin_start;
  logic        blur_busy, blur_done, blur_start;
  logic [5:0]  bin;
  logic        brief_busy, brief_done, brief_start;
  logic [255:0] desc;
  logic        pending_q, pending_bank_q;  // a descriptor waits for the record register
  logic        rec_valid_q;
  logic [383:0] rec_q;
  logic        rec_load;

  assign fetch_job_valid = job_valid_i && !busy_q[fill_bank_q];
  assign job_ready_o     = fetch_job_ready && !busy_q[fill_bank_q];
  assign accept          = job_valid_i && job_ready_o;
  assign bin_start       = mom_q[bin_bank_q] && !bin_busy;
  assign blur_start      = win_q[blur_bank_q] && !blur_busy;
  assign brief_start     = binned_q[brief_bank_q] && blurred_q[brief_bank_q] && !brief_busy &&
                           !pending_q;
  assign rec_load        = pending_q && (!rec_valid_q || rec_ready_i);

  // Byte offset of raw window row 0 (line y - 21, column x - 21) in its first word:
  // (image + (y - 21) * stride + x - 21) mod 8.
  logic [2:0] job_align, job_ymul, job_ylo;
  assign job_ylo   = job_y_i[2:0] - 3'd5;
  // (y - 21) * stride mod 8 as shifts and adds (no multiplier).
  assign job_ymul  = (job_ylo[0] ? job_stride_i[2:0] : 3'd0) +
                     (job_ylo[1] ? {job_stride_i[1:0], 1'b0} : 3'd0) +
                     (job_ylo[2] ? {job_stride_i[0], 2'b0} : 3'd0);
  assign job_align = job_image_addr_i[2:0] + job_ymul + job_x_i[2:0] - 3'd5;

  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      busy_q         <= '0;
      mom_q          <= '0;
      win_q          <= '0;
      blurred_q      <= '0;
      binned_q       <= '0;
      fill_bank_q    <= 1'b0;
      bin_bank_q     <= 1'b0;
      blur_bank_q    <= 1'b0;
      brief_bank_q   <= 1'b0;
      pending_q      <= 1'b0;
      pending_bank_q <= 1'b0;
      rec_valid_q    <= 1'b0;
    end else begin
      if (accept) begin
        busy_q[fill_bank_q] <= 1'b1;
        fill_bank_q         <= !fill_bank_q;
      end
      if (mom_valid) mom_q[mom_bank] <= 1'b1;
      if (win_valid) win_q[win_bank] <= 1'b1;
      if (bin_start) begin
        mom_q[bin_bank_q] <= 1'b0;
        bin_bank_q        <= !bin_bank_q;
      end
      // The bin unit finishes in order: its job is in the bank before bin_bank_q.
      if (bin_done) binned_q[!bin_bank_q] <= 1'b1;
      if (blur_start) begin
        win_q[blur_bank_q] <= 1'b0;
        blur_bank_q        <= !blur_bank_q;
      end
      // The blur unit finishes in order too.
      if (blur_done) blurred_q[!blur_bank_q] <= 1'b1;
      if (brief_start) begin
        binned_q[brief_bank_q]  <= 1'b0;
        blurred_q[brief_bank_q] <= 1'b0;
        brief_bank_q            <= !brief_bank_q;
      end
      if (brief_done) begin
        pending_q      <= 1'b1;
        pending_bank_q <= !brief_bank_q;
      end else if (rec_load) begin
        pending_q <= 1'b0;
      end
      if (rec_load) begin
        busy_q[pending_bank_q] <= 1'b0;
        rec_valid_q            <= 1'b1;
      end else if (rec_ready_i) begin
        rec_valid_q <= 1'b0;
      end
    end
  end

  always_ff @(posedge clk_i) begin
    if (accept) begin
      x_q[fill_bank_q]      <= job_x_i;
      y_q[fill_bank_q]      <= job_y_i;
      level_q[fill_bank_q]  <= job_level_i;
      score_q[fill_bank_q]  <= job_score_i;
      bins64_q[fill_bank_q] <= job_bins64_i;
      align_q[fill_bank_q]  <= job_align;
      stride_q[fill_bank_q] <= job_stride_i[2:0];
    end
    if (mom_valid) begin
      m10_q[mom_bank] <= m10;
      m01_q[mom_bank] <= m01;
    end
    if (bin_done) bin_q[!bin_bank_q] <= bin;
    if (rec_load) begin
      rec_q <= {desc,
                {{10{m01_q[pending_bank_q][21]}}, m01_q[pending_bank_q]},
                {{10{m10_q[pending_bank_q][21]}}, m10_q[pending_bank_q]},
                8'd0, 2'd0, bin_q[pending_bank_q], score_q[pending_bank_q],
                4'd0, level_q[pending_bank_q], 5'd0, y_q[pending_bank_q],
                5'd0, x_q[pending_bank_q]};
    end
  end

  assign rec_valid_o = rec_valid_q;
  assign rec_data_o  = rec_q;

  // ------------------------------------------------------------------------------------------
  // Units.
  // ------------------------------------------------------------------------------------------
  logic        raw_we, raw_re;
  logic [9:0]  raw_waddr, raw_raddr;
  logic [63:0] raw_wdata, raw_rdata;
  logic        win_we, win_re;
  logic [8:0]  win_waddr, win_raddr0, win_raddr1;
  logic [63:0] win_wdata, win_rdata0, win_rdata1;

  kpa_describe_fetch u_fetch (
    .clk_i,
    .rst_ni,
    .job_valid_i     (fetch_job_valid),
    .job_ready_o     (fetch_job_ready),
    .job_x_i,
    .job_y_i,
    .job_stride_i,
    .job_image_addr_i,
    .job_bank_i      (fill_bank_q),
    .rd_req_valid_o,
    .rd_req_ready_i,
    .rd_req_addr_o,
    .rd_req_beats_o,
    .rd_data_valid_i,
    .rd_data_ready_o,
    .rd_data_i,
    .win_we_o        (raw_we),
    .win_waddr_o     (raw_waddr),
    .win_wdata_o     (raw_wdata),
    .moments_valid_o (mom_valid),
    .moments_bank_o  (mom_bank),
    .m10_o           (m10),
    .m01_o           (m01),
    .window_valid_o  (win_valid),
    .window_bank_o   (win_bank)
  );

  kpa_describe_bin u_bin (
    .clk_i,
    .rst_ni,
    .start_i  (bin_start),
    .bins64_i (bins64_q[bin_bank_q]),
    .m10_i    (m10_q[bin_bank_q]),
    .m01_i    (m01_q[bin_bank_q]),
    .busy_o   (bin_busy),
    .done_o   (bin_done),
    .bin_o    (bin)
  );

  kpa_describe_blur u_blur (
    .clk_i,
    .rst_ni,
    .start_i     (blur_start),
    .bank_i      (blur_bank_q),
    .align_i     (align_q[blur_bank_q]),
    .stride_i    (stride_q[blur_bank_q]),
    .busy_o      (blur_busy),
    .done_o      (blur_done),
    .raw_re_o    (raw_re),
    .raw_raddr_o (raw_raddr),
    .raw_rdata_i (raw_rdata),
    .win_we_o    (win_we),
    .win_waddr_o (win_waddr),
    .win_wdata_o (win_wdata)
  );

  kpa_describe_brief u_brief (
    .clk_i,
    .rst_ni,
    .start_i      (brief_start),
    .bins64_i     (bins64_q[brief_bank_q]),
    .bin_i        (bin_q[brief_bank_q]),
    .bank_i       (brief_bank_q),
    .busy_o       (brief_busy),
    .done_o       (brief_done),
    .desc_o       (desc),
    .pat_addr_o,
    .pat_data_i,
    .win_re_o     (win_re),
    .win_raddr0_o (win_raddr0),
    .win_raddr1_o (win_raddr1),
    .win_rdata0_i (win_rdata0),
    .win_rdata1_i (win_rdata1)
  );

  // The raw window banks (43 rows of 8 words a bank).
  kpa_ram #(.Width(64), .Depth(1024)) u_raw (
    .clk_i,
    .we_i   (raw_we),
    .waddr_i(raw_waddr),
    .wdata_i(raw_wdata),
    .re_i   (raw_re),
    .raddr_i(raw_raddr),
    .rdata_o(raw_rdata)
  );

  // The blurred window banks, twice (one read port per pattern point of a test).
  kpa_ram #(.Width(64), .Depth(512)) u_win0 (
    .clk_i,
    .we_i   (win_we),
    .waddr_i(win_waddr),
    .wdata_i(win_wdata),
    .re_i   (win_re),
    .raddr_i(win_raddr0),
    .rdata_o(win_rdata0)
  );

  kpa_ram #(.Width(64), .Depth(512)) u_win1 (
    .clk_i,
    .we_i   (win_we),
    .waddr_i(win_waddr),
    .wdata_i(win_wdata),
    .re_i   (win_re),
    .raddr_i(win_raddr1),
    .rdata_o(win_rdata1)
  );

`ifndef SYNTHESIS
  // Results come back to a bank that holds a job, and in order.
  a_mom_busy: assert property (@(posedge clk_i) disable iff (!rst_ni)
      mom_valid |-> busy_q[mom_bank] && !mom_q[mom_bank]);
  a_win_busy: assert property (@(posedge clk_i) disable iff (!rst_ni)
      win_valid |-> busy_q[win_bank] && !win_q[win_bank]);
  // A bank's raw window is not rewritten while the blur may read it, nor its blurred window
  // while its BRIEF may read it.
  a_no_raw_overwrite: assert property (@(posedge clk_i) disable iff (!rst_ni)
      raw_we |-> busy_q[raw_waddr[9]] && !(blur_busy && raw_waddr[9] == !blur_bank_q));
  a_no_overwrite: assert property (@(posedge clk_i) disable iff (!rst_ni)
      win_we |-> busy_q[win_waddr[8]] && !(brief_busy && win_waddr[8] == !brief_bank_q));
  a_bin_in_order: assert property (@(posedge clk_i) disable iff (!rst_ni)
      bin_done |-> busy_q[!bin_bank_q] && !binned_q[!bin_bank_q]);
  a_blur_in_order: assert property (@(posedge clk_i) disable iff (!rst_ni)
      blur_done |-> busy_q[!blur_bank_q] && !blurred_q[!blur_bank_q]);
  a_rec_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      rec_valid_o && !rec_ready_i |=> rec_valid_o && $stable(rec_data_o));
  a_job_stable: assert property (@(posedge clk_i) disable iff (!rst_ni)
      job_valid_i && !job_ready_o |=> job_valid_i);
  // The blur reads only raw words that the fetch wrote for the bank's job, and the BRIEF unit
  // only blurred words that the blur wrote for it: raw_seen_q and win_seen_q mark the words
  // written since the bank took its job.
  logic [1023:0] raw_seen_q;
  logic [511:0]  win_seen_q;
  always_ff @(posedge clk_i or negedge rst_ni) begin
    if (!rst_ni) begin
      raw_seen_q <= '0;
      win_seen_q <= '0;
    end else begin
      if (accept) begin
        raw_seen_q[{fill_bank_q, 9'd0} +: 512] <= '0;
        win_seen_q[{fill_bank_q, 8'd0} +: 256] <= '0;
      end
      if (raw_we) raw_seen_q[raw_waddr] <= 1'b1;
      if (win_we) win_seen_q[win_waddr] <= 1'b1;
    end
  end
  a_raw_seen: assert property (@(posedge clk_i) disable iff (!rst_ni)
      raw_re |-> raw_seen_q[raw_raddr]);
  a_win_seen: assert property (@(posedge clk_i) disable iff (!rst_ni)
      win_re |-> win_seen_q[win_raddr0] && win_seen_q[win_raddr1]);
  a_accept_write: assert property (@(posedge clk_i) disable iff (!rst_ni)
      accept && (raw_we && raw_waddr[9] == fill_bank_q || win_we && win_waddr[8] == fill_bank_q)
      |-> 1'b0);
`endif

endmodule
